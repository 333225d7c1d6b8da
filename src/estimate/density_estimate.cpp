#include "estimate/density_estimate.h"

#include <gmpxx.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "vkd/error.h"

namespace vkd {

std::vector<Stage> parse_stages(const std::string& list) {
  std::vector<Stage> out;
  std::size_t s = 0;
  while (s <= list.size()) {
    std::size_t c = list.find(',', s);
    std::string name = list.substr(s, c == std::string::npos ? std::string::npos : c - s);
    bool found = false;
    for (std::size_t i = 0; i < kStageNames.size(); ++i)
      if (name == kStageNames[i]) {
        out.push_back(Stage(i));
        found = true;
      }
    if (!found) throw InputError("unknown stage '" + name + "' (none, VO, VONO, VONOVA, VONOVANA)");
    if (c == std::string::npos) break;
    s = c + 1;
  }
  return out;
}

const char* coplanar_ancestors_name(CoplanarAncestors c) {
  for (const auto& [name, v] : kCoplanarAncestorsNames)
    if (v == c) return name;
  return "?";
}

Factors ExactNormalizer::factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                                 bool need_observer, const std::vector<Vec3>& ancestors,
                                 const std::vector<double>& /*weights: the exact work does not use them*/) const {
  Factors f;
  f.tangent = ref_.tangent_factor(k, x, tri).to_double();
  if (need_observer && y) {
    ExactQueryResult r = ref_.query(k, x, y, ancestors, {});
    f.observer = r.observer->factor.to_double();
    for (const auto& d : r.ancestors) f.ancestors.push_back(d.factor.to_double());
    f.ancestors_stderr.assign(f.ancestors.size(), 0.0);
  }
  return f;
}

DensityEstimator::DensityEstimator(const ExactReference& ref, const Normalizer& norm, const KernelBox& k,
                                   const std::optional<Vec3>& y, const PhotonMap& photons,
                                   CoplanarAncestors coplanar)
    : ref_(ref), norm_(norm), k_(k), y_(y), map_(photons), coplanar_(coplanar) {}

PointEstimate DensityEstimator::estimate(const Vec3& x, const std::vector<Stage>& stages) const {
  std::vector<std::size_t> on = ref_.triangles_containing(x);
  if (on.empty()) throw InputError("x = (" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " +
                                   std::to_string(x[2]) + ") lies on no scene triangle");
  return estimate(x, on.front(), stages);
}

bool DensityEstimator::ancestor_in_plane(const Photon& p, std::size_t tri) const {
  // The point itself, or (when the tracer knows it) the triangle it lies on: a hit point on a
  // tilted triangle is a double near, not on, its plane (vkd render settles it 1e-9 off).
  if (ref_.in_plane_of(tri, p.ancestor)) return true;
  return p.ancestor_tri != kNoTriangle && p.ancestor_tri < ref_.scene().triangles.size() && ref_.coplanar(p.ancestor_tri, tri);
}

PointEstimate DensityEstimator::estimate(const Vec3& x, std::size_t tri, const std::vector<Stage>& stages) const {
  auto t0 = std::chrono::steady_clock::now();
  PointEstimate pe;
  pe.triangle = tri;
  auto any = [&](bool (*need)(Stage)) { return std::any_of(stages.begin(), stages.end(), need); };
  const bool need_y = any(needs_observer), need_observer_factor = any(needs_observer_factor),
             need_va = any(needs_ancestor_visibility), need_ancestor_factors = any(needs_ancestor_factors);
  if (need_y && !y_) throw InputError("stages other than none need an observer (\"observer\": [x, y, z])");

  // Photons in the closed box, decided exactly: |p - x| <= h on every axis.
  Vec3 lo, hi;
  for (int m = 0; m < 3; ++m) {
    lo[m] = std::nextafter(x[m] - k_.h[m], -HUGE_VAL);
    hi[m] = std::nextafter(x[m] + k_.h[m], HUGE_VAL);
  }
  struct Used {
    std::size_t i;
    mpq_class w;  // K_i P_i, exactly
    bool vo = false, va = false;
  };
  std::vector<Used> used;
  for (std::size_t i : map_.in_box(lo, hi)) {
    const Photon& p = map_.photons()[i];
    mpq_class K(27, 64);
    bool inside = true;
    for (int m = 0; m < 3 && inside; ++m) {
      mpq_class u = (mpq_class(p.p[m]) - mpq_class(x[m])) / mpq_class(k_.h[m]);
      if (u < -1 || u > 1) inside = false;
      K *= 1 - u * u;
    }
    if (!inside) continue;
    // A photon of zero weight (on the boundary of B(x), where K = 0, or of zero power) adds
    // nothing: it is not used (nor counted in photons_used, nor is its ancestor).
    mpq_class w = K * mpq_class(p.power);
    if (w == 0) continue;
    used.push_back({i, std::move(w)});
  }
  // Visibility, only where a stage needs it.
  std::vector<Vec3> ancestors;
  std::vector<mpq_class> S_anc;  // per ancestor: its photons' K P (what its factor divides)
  std::map<Vec3, std::size_t> ancestor_index;
  for (auto& u : used) {
    const Photon& p = map_.photons()[u.i];
    if (need_y) u.vo = ref_.visible(*y_, p.p, {p.tri});
    if (need_va && u.vo) {
      u.va = !(coplanar_ == CoplanarAncestors::Blind && ancestor_in_plane(p, pe.triangle)) &&
             ref_.visible(p.ancestor, x, {pe.triangle});
      if (u.va && need_ancestor_factors) {
        if (!ancestor_index.count(p.ancestor)) {
          ancestor_index[p.ancestor] = ancestors.size();
          ancestors.push_back(p.ancestor);
          S_anc.push_back(0);
        }
        S_anc[ancestor_index[p.ancestor]] += u.w;
      }
    }
  }
  std::vector<double> weights;
  for (const auto& w : S_anc) weights.push_back(w.get_d());
  Factors f = norm_.factors(k_, x, pe.triangle, y_, need_observer_factor,
                            need_ancestor_factors ? ancestors : std::vector<Vec3>{}, weights);
  pe.F_t = f.tangent;
  pe.F_observer = f.observer;

  auto sum_of = [&](auto pred, std::size_t& n) {
    mpq_class s = 0;
    n = 0;
    for (const auto& u : used)
      if (pred(u)) {
        s += u.w;
        ++n;
      }
    return s;
  };
  // E = S / F, with the delta-method standard error S se(F) / F^2. Zero factor: zero estimate.
  auto divide = [](const mpq_class& S, double F, double seF, StageEstimate& st) {
    st.factor = F;
    if (F > 0) {
      st.E = S.get_d() / F;
      st.E_stderr = std::fabs(S.get_d()) * seF / (F * F);
    }
  };
  pe.stages.resize(5);
  for (Stage s : stages) {
    StageEstimate st;
    std::size_t n = 0;
    switch (s) {
      case Stage::None: divide(sum_of([](const Used&) { return true; }, n), f.tangent, f.tangent_stderr, st); break;
      case Stage::VO: divide(sum_of([](const Used& u) { return u.vo; }, n), f.tangent, f.tangent_stderr, st); break;
      case Stage::VONO: divide(sum_of([](const Used& u) { return u.vo; }, n), f.observer, f.observer_stderr, st); break;
      case Stage::VONOVA:
        divide(sum_of([](const Used& u) { return u.vo && u.va; }, n), f.observer, f.observer_stderr, st);
        break;
      case Stage::VONOVANA: {
        for (const auto& u : used) n += u.vo && u.va;
        double var = 0;
        for (std::size_t j = 0; j < ancestors.size(); ++j) {
          if (!(f.ancestors[j] > 0)) continue;
          const double Sj = weights[j];
          st.E += Sj / f.ancestors[j];
          double se = std::fabs(Sj) * f.ancestors_stderr[j] / (f.ancestors[j] * f.ancestors[j]);
          var += se * se;
        }
        st.E_stderr = std::sqrt(var);
        st.distinct_ancestors = ancestors.size();
        break;
      }
    }
    st.photons_used = n;
    pe.stages[std::size_t(s)] = st;
  }
  pe.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pe;
}

}  // namespace vkd
