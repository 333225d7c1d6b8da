// geometry.h: plain double-precision points and triangles, the input types of vkd.
#pragma once
#include <array>
#include <cmath>
#include <vector>

namespace vkd {

/// A point or vector in scene units (double; its exact binary value is the input).
using Vec3 = std::array<double, 3>;

/// A scene triangle: three vertices in scene units, in file order.
using Triangle = std::array<Vec3, 3>;

/// 3-vectors of any number type T (double, double-double, exact rationals, intervals): the one
/// definition of their differences, sums, dot and cross products for the exact, double-double and
/// double paths. Each is evaluated in the order written, so a floating-point T rounds the same
/// way wherever it is used.
template <class T>
std::array<T, 3> sub3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class T>
std::array<T, 3> add3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class T>
T dot3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
std::array<T, 3> cross3(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

inline Vec3 operator-(const Vec3& a, const Vec3& b) { return sub3(a, b); }
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return add3(a, b); }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return dot3(a, b); }
inline Vec3 cross(const Vec3& a, const Vec3& b) { return cross3(a, b); }
inline bool finite(const Vec3& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

/// True when v lies on the plane of T, evaluated in double (N . (v - T0) == 0 with N the cross
/// product of T's edges): the fast paths' edge-on test (the exact reference decides it exactly).
inline bool plane_contains(const Triangle& T, const Vec3& v) { return dot(cross(T[1] - T[0], T[2] - T[0]), v - T[0]) == 0; }

/// Sutherland-Hodgman in double: keeps the part of the convex polygon `poly` where g >= 0 (g
/// affine); `tmp` is scratch space.
template <class G>
void clip_half_space(std::vector<Vec3>& poly, std::vector<Vec3>& tmp, const G& g) {
  tmp.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = poly[i];
    const Vec3& b = poly[(i + 1) % n];
    const double ga = g(a), gb = g(b);
    if (ga >= 0) tmp.push_back(a);
    if ((ga >= 0) != (gb >= 0)) tmp.push_back(a + (ga / (ga - gb)) * (b - a));
  }
  poly.swap(tmp);
}

}  // namespace vkd
