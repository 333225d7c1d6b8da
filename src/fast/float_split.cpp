#include "fast/float_split.h"

#include <chrono>
#include <cmath>

#include "vkd/piece_finish.h"
#include "vkd/split_visibility.h"

namespace vkd::fast {

namespace {

// F and area of a domain: (27/64) kernel |N|/|N_k| and area |N|/|N_k| per receiver.
// \warning one square root per receiver (the area element).
void values(const SplitDomain<double>& d, double& F, double& A, bool& negative) {
  F = A = 0;
  for (const auto& t : d.terms) {
    const PieceValues<double> v = finish_piece(t.integral, area_element(t.frame));
    const double f = v.factor, a = v.area;
    if (f < 0 || a < 0) negative = true;
    F += f;
    A += a;
  }
}

}  // namespace

FloatSplitEstimate float_split(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                               const std::vector<Vec3>& ancestors) {
  const auto t0 = std::chrono::steady_clock::now();
  FloatSplitEstimate out;
  QueryEstimate& e = out.estimate;
  SplitVisibility<double> split(s.triangles, [&](const Vec3& lo, const Vec3& hi) { return s.rays.triangles_near_box(lo, hi); });
  try {
    SplitResult<double> r = split.query(k, x, y, ancestors);
    bool neg = false;
    values(r.full, e.full.value, e.area_full, neg);
    for (const auto& p : r.full.pieces) out.pieces += p.size();
    out.full_pieces = r.full.terms.size();
    if (r.observer) {
      double F, A;
      values(*r.observer, F, A, neg);
      e.observer = Value{F, 0};
      e.area_observer = A;
      for (const auto& p : r.observer->pieces) out.pieces += p.size();
      for (const auto& d : r.ancestors) {
        values(d, F, A, neg);
        e.ancestors.push_back({F, 0});
        e.area_ancestors.push_back(A);
        for (const auto& p : d.pieces) out.pieces += p.size();
      }
    }
    if (neg) out.failures.push_back("negative");
    auto bad = [](double v) { return !std::isfinite(v); };
    bool nan = bad(e.full.value) || (e.observer && bad(e.observer->value));
    for (const auto& a : e.ancestors) nan = nan || bad(a.value);
    if (nan) out.failures.push_back("nan");
    if (e.observer && e.observer->value > e.full.value) out.failures.push_back("observer > full");
    for (const auto& a : e.ancestors)
      if (e.observer && a.value > e.observer->value) {
        out.failures.push_back("ancestor > observer");
        break;
      }
  } catch (const std::exception& ex) {
    out.failures.push_back(std::string("exception: ") + ex.what());
    e.full.value = NAN;
    if (y) {
      e.observer = Value{NAN, 0};
      e.ancestors.assign(ancestors.size(), Value{NAN, 0});
      e.area_observer = NAN;
      e.area_ancestors.assign(ancestors.size(), NAN);
    }
  }
  e.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace vkd::fast
