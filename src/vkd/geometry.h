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

}  // namespace vkd
