// surface_point.h: hit points put back on their triangle's plane where that is exact, and the
// normal facing a given side. Shared by the photon tracer, the camera and the reference.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "vkd/geometry.h"

namespace vkd::render {

/// Index m when all three vertices of T share coordinate m exactly (an axis-aligned plane), else -1.
inline int axis_plane(const Triangle& T) {
  for (int m = 0; m < 3; ++m)
    if (T[0][m] == T[1][m] && T[1][m] == T[2][m]) return m;
  return -1;
}

/// p with its coordinate normal to T's plane set to the plane's value when T is axis-aligned, so
/// that the point lies on T exactly (the exact estimator finds x's triangle by exact containment).
inline Vec3 snap_to_plane(const Triangle& T, Vec3 p) {
  const int m = axis_plane(T);
  if (m >= 0) p[m] = T[0][m];
  return p;
}

/// The unit normal of T on the side the direction `toward` points to (two-sided surfaces).
inline Vec3 facing_normal(const Triangle& T, const Vec3& toward);

/// tnear of rays leaving a surface (unit directions): 1e-6 of the scene's bounding-box diagonal,
/// far above Embree's float rounding of the origin (~1e-7 of the coordinates), so that a bounce
/// never hits a coplanar neighbour or a duplicated face at t ~ 0 (the own triangle is excluded by
/// index as well). Light that would travel less than this far is lost (measured: none in the tests).
inline double bounce_tnear(const std::vector<Triangle>& tris) {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& t : tris)
    for (const auto& p : t)
      for (int m = 0; m < 3; ++m) lo[m] = std::min(lo[m], p[m]), hi[m] = std::max(hi[m], p[m]);
  const Vec3 d = hi - lo;
  return 1e-6 * std::sqrt(dot(d, d));
}

/// A hit point made consistent with the exact visibility contract: on an axis-aligned triangle,
/// put on its plane exactly (snap_to_plane); on a tilted one, where the plane holds almost no
/// double point, moved by 1e-9 of max(|p|, 1) along the normal to the side `toward` (the side the
/// ray came from), so that rounding never puts it behind its own plane, where a coplanar neighbour
/// or a duplicated face (the Cornell box has two) would block every segment leaving it.
inline Vec3 settle_on(const Triangle& T, const Vec3& p, const Vec3& toward) {
  if (axis_plane(T) >= 0) return snap_to_plane(T, p);
  const double s = 1e-9 * std::max({std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2]), 1.0});
  return p + s * facing_normal(T, toward);
}

/// The unit normal of T on the side the direction `toward` points to (two-sided surfaces).
inline Vec3 facing_normal(const Triangle& T, const Vec3& toward) {
  Vec3 n = cross(T[1] - T[0], T[2] - T[0]);
  const double l = std::sqrt(dot(n, n));
  n = (1.0 / l) * n;
  return dot(n, toward) < 0 ? -1.0 * n : n;
}

}  // namespace vkd::render
