#include "render/stage_skips.h"

#include <algorithm>
#include <cmath>

#include "render/surface_point.h"

namespace vkd::render {

namespace {
bool boxes_meet(const Triangle& T, const Vec3& lo, const Vec3& hi) {
  for (int m = 0; m < 3; ++m) {
    const double a = std::min({T[0][m], T[1][m], T[2][m]}), b = std::max({T[0][m], T[1][m], T[2][m]});
    if (b < lo[m] || a > hi[m]) return false;
  }
  return true;
}
}  // namespace

bool only_coplanar_in(const std::vector<Triangle>& tris, std::size_t tri, const Vec3& lo, const Vec3& hi, const Vec3& v,
                      const Vec3& blo, const Vec3& bhi) {
  const int m = axis_plane(tris[tri]);
  if (m < 0) return false;
  const double c = tris[tri][0][m];
  for (const auto& T : tris) {
    if (!boxes_meet(T, lo, hi) || (T[0][m] == c && T[1][m] == c && T[2][m] == c)) continue;
    const int mt = axis_plane(T);
    if (mt >= 0 && T[0][mt] == v[mt] && !boxes_meet(T, blo, bhi)) continue;  // v lies in T's plane: T never blocks from v
    return false;
  }
  return true;
}

bool near_other_surface(const std::vector<Triangle>& tris, std::size_t tri, const Vec3& lo, const Vec3& hi) {
  const Triangle& X = tris[tri];
  Vec3 n = cross(X[1] - X[0], X[2] - X[0]);
  n = (1.0 / std::sqrt(dot(n, n))) * n;
  const double tol = 1e-9 * std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) * 1e3;
  for (const auto& T : tris) {
    if (!boxes_meet(T, lo, hi)) continue;
    bool coplanar = true;
    for (const auto& v : T) coplanar = coplanar && std::fabs(dot(n, v - X[0])) <= tol;
    if (!coplanar) return true;
  }
  return false;
}

Factors ReuseNormalizer::factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                                 bool need_observer, const std::vector<Vec3>& ancestors,
                                 const std::vector<double>& weights) const {
  std::vector<char> free(ancestors.size(), 0);
  std::vector<Vec3> ask;
  std::vector<double> ask_weights;
  const int m = axis_plane(tris_[tri]);
  Vec3 blo, bhi;
  for (int d = 0; d < 3; ++d) {
    blo[d] = std::nextafter(x[d] - k.h[d], -HUGE_VAL);
    bhi[d] = std::nextafter(x[d] + k.h[d], HUGE_VAL);
  }
  for (std::size_t j = 0; j < ancestors.size(); ++j) {
    const Vec3& a = ancestors[j];
    Vec3 lo, hi;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::nextafter(std::min(x[d] - k.h[d], a[d]), -HUGE_VAL);
      hi[d] = std::nextafter(std::max(x[d] + k.h[d], a[d]), HUGE_VAL);
    }
    free[j] = m >= 0 && a[m] != tris_[tri][0][m] && only_coplanar_in(tris_, tri, lo, hi, a, blo, bhi);
    if (!free[j]) {
      ask.push_back(a);
      if (weights.size() == ancestors.size()) ask_weights.push_back(weights[j]);
    }
  }
  Factors f = base_.factors(k, x, tri, y, need_observer || !ancestors.empty(), ask, ask_weights);
  Factors out = f;
  out.ancestors.clear();
  out.ancestors_stderr.clear();
  std::size_t next = 0;
  for (std::size_t j = 0; j < ancestors.size(); ++j) {
    if (free[j]) {
      out.ancestors.push_back(f.observer);
      out.ancestors_stderr.push_back(f.observer_stderr);
    } else {
      out.ancestors.push_back(f.ancestors[next]);
      out.ancestors_stderr.push_back(f.ancestors_stderr[next]);
      ++next;
    }
  }
  reused += long(std::count(free.begin(), free.end(), 1));
  total += long(ancestors.size());
  return out;
}

}  // namespace vkd::render
