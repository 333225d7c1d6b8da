// double_double.h: double-double numbers (an unevaluated sum hi + lo of two doubles, about 106
// bits) built from error-free transformations (TwoSum, and TwoProduct with fma). The number type
// the `closed-form` method runs its templated algorithm in (plane_frame.h, polygon_integral.h), so
// that the cancellations of stiff cases (p - x far from the origin, 1 - u^2 next to a box face,
// plane offsets of big tilted triangles, cross products of slivers) cost ~1e-32 instead of ~1e-16.
// Not exact: a compensated double. Assumes no overflow or underflow of the products.
#pragma once
#include <cmath>

namespace vkd {

struct DD {
  double hi = 0, lo = 0;
  DD() = default;
  DD(double h) : hi(h), lo(0) {}  // NOLINT: implicit, like a double
  DD(int v) : hi(v), lo(0) {}     // NOLINT
  DD(long v) : hi(double(v)), lo(double(v - long(double(v)))) {}  // NOLINT
  static DD raw(double h, double l) {
    DD r;
    r.hi = h;
    r.lo = l;
    return r;
  }
  explicit operator double() const { return hi + lo; }

  /// a + b exactly as s + e (Knuth's TwoSum).
  static DD two_sum(double a, double b) {
    const double s = a + b, bb = s - a;
    return raw(s, (a - (s - bb)) + (b - bb));
  }
  /// a + b exactly when |a| >= |b| (Dekker's FastTwoSum).
  static DD fast_two_sum(double a, double b) {
    const double s = a + b;
    return raw(s, b - (s - a));
  }
  /// a * b exactly as p + e (TwoProduct with fma).
  static DD two_prod(double a, double b) {
    const double p = a * b;
    return raw(p, std::fma(a, b, -p));
  }
};

inline DD operator+(const DD& a, const DD& b) {
  DD s = DD::two_sum(a.hi, b.hi), t = DD::two_sum(a.lo, b.lo);
  s.lo += t.hi;
  s = DD::fast_two_sum(s.hi, s.lo);
  s.lo += t.lo;
  return DD::fast_two_sum(s.hi, s.lo);
}
inline DD operator-(const DD& a) { return DD::raw(-a.hi, -a.lo); }
inline DD operator-(const DD& a, const DD& b) { return a + (-b); }
inline DD operator*(const DD& a, const DD& b) {
  DD p = DD::two_prod(a.hi, b.hi);
  p.lo += a.hi * b.lo + a.lo * b.hi;
  return DD::fast_two_sum(p.hi, p.lo);
}
inline DD operator/(const DD& a, const DD& b) {
  const double q1 = a.hi / b.hi;
  DD r = a - DD(q1) * b;
  const double q2 = r.hi / b.hi;
  r = r - DD(q2) * b;
  const double q3 = r.hi / b.hi;
  return DD::fast_two_sum(q1, q2) + DD(q3);
}
inline DD& operator+=(DD& a, const DD& b) { return a = a + b; }
inline DD& operator-=(DD& a, const DD& b) { return a = a - b; }
inline DD& operator*=(DD& a, const DD& b) { return a = a * b; }
inline DD& operator/=(DD& a, const DD& b) { return a = a / b; }
inline bool operator==(const DD& a, const DD& b) { return a.hi == b.hi && a.lo == b.lo; }
inline bool operator!=(const DD& a, const DD& b) { return !(a == b); }
inline bool operator<(const DD& a, const DD& b) { return a.hi < b.hi || (a.hi == b.hi && a.lo < b.lo); }
inline bool operator>(const DD& a, const DD& b) { return b < a; }
inline bool operator<=(const DD& a, const DD& b) { return !(b < a); }
inline bool operator>=(const DD& a, const DD& b) { return !(a < b); }
inline DD abs(const DD& a) { return a < DD(0) ? -a : a; }
/// Square root, one Newton step on the double root (accurate to about 2^-104 relative).
inline DD sqrt(const DD& a) {
  if (!(a.hi > 0)) return DD(0);
  const double s = std::sqrt(a.hi);
  const DD r = a - DD::two_prod(s, s);
  return DD::fast_two_sum(s, r.hi / (2 * s));
}

}  // namespace vkd
