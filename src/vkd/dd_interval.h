// dd_interval.h: certified double-double numbers in midpoint-radius form, m +- r, with m a
// double-double (double_double.h) and r a double: every operation's result certainly holds the
// exact result of any operands within their radii. A fast first enclosure of the exact kernel
// integrals (exact_piece.h), ahead of MPFR intervals and exact rationals; never decides a
// predicate.
//
// The rounding error of each double-double operation on the midpoints is bounded a priori, as
// proved by Joldes, Muller and Popescu ("Tight and rigorous error bounds for basic building
// blocks of double-word arithmetic", ACM TOMS 44(2), 2017), with u = 2^-53: addition (their
// AccurateDWPlusDW, our operator+) 3u^2 + 13u^3, multiplication (DWTimesDW1/2/3, ours with or
// without a fused multiply-add) at most 7u^2, relative to the exact result of the midpoints. vkd
// uses 2^-100 (> 8 times either bound) for both, and division (operator/ by an exact divisor,
// divide() by an inexact one) bounded by 2^-96 (their DWDivDW bound is 15u^2 < 2^-102). Radii are computed in round-to-nearest
// double arithmetic and then enlarged by the relative factor 1 + 2^-48, which covers the at most
// five roundings of each radius formula; an absolute 2^-1000 per operation covers underflow of
// the low parts. Not for values beyond about 2^900 in magnitude (no overflow handling).
#pragma once
#include <cmath>
#include <stdexcept>

#include "vkd/double_double.h"

namespace vkd {

class DDInterval {
 public:
  DDInterval() = default;
  DDInterval(double v) : m_(v) {}  // NOLINT: exact
  DDInterval(int v) : m_(v) {}     // NOLINT: exact
  DDInterval(long v) : m_(v) {}    // NOLINT: exact (a 64-bit integer is hi + lo)
  /// m +- r, for r >= 0 that bounds the distance of the value from m.
  static DDInterval around(const DD& m, double r) {
    DDInterval x;
    x.m_ = m;
    x.r_ = r;
    return x;
  }
  const DD& mid() const { return m_; }
  double rad() const { return r_; }

  /// Every value within the enclosure is > 0: m.hi > 0 and r < m.hi / 2, since the midpoint
  /// hi + lo is at least hi (1 - 2^-53) for a normalized double-double.
  bool certainly_positive() const { return m_.hi > 0 && r_ < 0.5 * m_.hi; }

  /// Exactly zero (midpoint 0, radius 0): sums and products with it are exact.
  bool is_exact_zero() const { return m_.hi == 0 && m_.lo == 0 && r_ == 0; }

  friend DDInterval operator+(const DDInterval& a, const DDInterval& b) {
    if (b.is_exact_zero()) return a;
    if (a.is_exact_zero()) return b;
    DDInterval s;
    s.m_ = a.m_ + b.m_;
    s.r_ = widen(a.r_ + b.r_ + kOpError * std::fabs(s.m_.hi));
    return s;
  }
  friend DDInterval operator-(const DDInterval& a) { return around(-a.m_, a.r_); }  // exact
  friend DDInterval operator-(const DDInterval& a, const DDInterval& b) { return a + (-b); }
  friend DDInterval operator*(const DDInterval& a, const DDInterval& b) {
    if (a.is_exact_zero() || b.is_exact_zero()) return DDInterval(0);
    DDInterval p;
    p.m_ = a.m_ * b.m_;
    // |xy - m_a m_b| <= |m_a| r_b + |m_b| r_a + r_a r_b, and |m| <= |m.hi| (1 + 2^-52)
    const double ma = std::fabs(a.m_.hi), mb = std::fabs(b.m_.hi);
    p.r_ = widen(ma * b.r_ + mb * a.r_ + a.r_ * b.r_ + kOpError * std::fabs(p.m_.hi));
    return p;
  }
  /// Division by an exact nonzero divisor (radius 0), such as the integers of the monomial weights.
  friend DDInterval operator/(const DDInterval& a, const DDInterval& b) {
    if (b.r_ != 0 || b.m_.hi == 0) throw std::logic_error("DDInterval: division by an inexact or zero divisor");
    if (a.is_exact_zero()) return DDInterval(0);
    DDInterval q;
    q.m_ = a.m_ / b.m_;
    q.r_ = widen(a.r_ / std::fabs(b.m_.hi) + 0x1p-96 * std::fabs(q.m_.hi));
    return q;
  }
  /// Division by an inexact divisor: false (q unchanged) when b's enclosure is not clear of zero
  /// (r_b >= |m_b.hi| / 2). For values x, y within a and b, |x / y - m_a / m_b| <=
  /// (r_a + |m_a / m_b| r_b) / (|m_b| - r_b); with |m_a / m_b| <= |q.hi| (1 + 2^-50) (the
  /// quotient's rounding, 2^-96, is far below), |m_b| >= |m_b.hi| (1 - 2^-52), plus the quotient's
  /// own rounding bound as in operator/.
  friend bool divide(const DDInterval& a, const DDInterval& b, DDInterval& q) {
    const double mb = std::fabs(b.m_.hi);
    if (!(b.r_ < 0.5 * mb)) return false;
    if (b.r_ == 0) {
      q = a / b;
      return true;
    }
    if (a.is_exact_zero()) {
      q = DDInterval(0);
      return true;
    }
    DDInterval out;
    out.m_ = a.m_ / b.m_;
    const double mq = std::fabs(out.m_.hi) * (1 + 0x1p-50);
    out.r_ = widen((a.r_ + mq * b.r_) / (mb * (1 - 0x1p-50) - b.r_) + 0x1p-96 * mq);
    q = out;
    return true;
  }
  DDInterval& operator+=(const DDInterval& b) { return *this = *this + b; }
  DDInterval& operator-=(const DDInterval& b) { return *this = *this - b; }
  DDInterval& operator*=(const DDInterval& b) { return *this = *this * b; }
  DDInterval& operator/=(const DDInterval& b) { return *this = *this / b; }
  /// True only for identical representations: 0 == 0 says "exactly zero" (radius 0), which lets
  /// the polynomial code skip terms that are exactly zero and nothing else.
  friend bool operator==(const DDInterval& a, const DDInterval& b) { return a.m_ == b.m_ && a.r_ == b.r_; }
  friend bool operator!=(const DDInterval& a, const DDInterval& b) { return !(a == b); }

 private:
  static constexpr double kOpError = 0x1p-100;
  // Enlarges a radius computed in round-to-nearest for its own rounding errors, plus underflow.
  static double widen(double r) { return r * (1 + 0x1p-48) + 0x1p-1000; }
  DD m_;
  double r_ = 0;
};

}  // namespace vkd
