// line_plane.h: where the line through two double points meets a plane, exactly, in the plane
// frame's projection coordinates. No CGAL type: integer (GMP) arithmetic on the double inputs.
#pragma once
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "vkd/exact_piece.h"  // dd_interval
#include "vkd/geometry.h"
#include "vkd/polygon_integral.h"

namespace vkd::exact_detail {

/// A dyadic rational m 2^e (m an integer), exact; the inputs' doubles and their sums and products.
struct Dyadic {
  mpz_class m;
  long e = 0;
  explicit Dyadic(double d) {
    if (d == 0) return;
    int x;
    const double f = std::frexp(d, &x);  // d = f 2^x, 0.5 <= |f| < 1: ldexp(f, 53) is an integer
    m = static_cast<long>(std::ldexp(f, 53));
    e = long(x) - 53;
  }
  Dyadic(mpz_class m_, long e_) : m(std::move(m_)), e(e_) {}
  /// q as m 2^e when its denominator is a power of two.
  static bool of(const mpq_class& q, Dyadic& out) {
    const mpz_class& d = q.get_den();
    if (mpz_popcount(d.get_mpz_t()) != 1) return false;
    out = Dyadic(q.get_num(), -long(mpz_sizeinbase(d.get_mpz_t(), 2) - 1));
    return true;
  }
  /// A certified double-double enclosure (dd_interval.h): hi = m truncated to a double, lo = the
  /// rest truncated (error below 2^-52 |lo|; none when the rest has at most 53 bits), times 2^e
  /// (exact but for underflow, which 2^-1000 covers; m 2^e far below 2^900, as a scene's planes).
  DDInterval enclosure() const {
    if (m == 0) return DDInterval(0);
    const double hi = mpz_get_d(m.get_mpz_t());
    mpz_class r(hi);
    r = m - r;
    const double lo = mpz_get_d(r.get_mpz_t());
    const int x = int(e);
    const bool exact = mpz_sizeinbase(r.get_mpz_t(), 2) <= 53 && x > -900;  // (and the scaling cannot underflow)
    const DD d = DD::fast_two_sum(hi, lo);
    return DDInterval::around(DD::raw(std::ldexp(d.hi, x), std::ldexp(d.lo, x)),
                              exact ? 0.0 : std::ldexp(std::fabs(lo) * 0x1p-52, x) * (1 + 0x1p-48) + 0x1p-1000);
  }
  friend Dyadic operator*(const Dyadic& a, const Dyadic& b) { return Dyadic(a.m * b.m, a.e + b.e); }
  friend Dyadic operator+(const Dyadic& a, const Dyadic& b) {
    if (a.m == 0) return b;
    if (b.m == 0) return a;
    const long e = std::min(a.e, b.e);
    mpz_class s = a.m, t = b.m;
    if (a.e > e) mpz_mul_2exp(s.get_mpz_t(), s.get_mpz_t(), mp_bitcnt_t(a.e - e));
    if (b.e > e) mpz_mul_2exp(t.get_mpz_t(), t.get_mpz_t(), mp_bitcnt_t(b.e - e));
    return Dyadic(s + t, e);
  }
  friend Dyadic operator-(const Dyadic& a) { return Dyadic(-a.m, a.e); }
  friend Dyadic operator-(const Dyadic& a, const Dyadic& b) { return a + (-b); }
};

/// a / b (b != 0) as a canonical rational: one gcd.
inline mpq_class quotient(const Dyadic& a, const Dyadic& b) {
  mpq_class q;
  mpz_class& n = q.get_num();
  mpz_class& d = q.get_den();
  n = a.m;
  d = b.m;
  if (a.e > b.e) mpz_mul_2exp(n.get_mpz_t(), n.get_mpz_t(), mp_bitcnt_t(a.e - b.e));
  if (b.e > a.e) mpz_mul_2exp(d.get_mpz_t(), d.get_mpz_t(), mp_bitcnt_t(b.e - a.e));
  q.canonicalize();
  return q;
}

/// The plane N . (p - A) = 0 with a frame's projection axes i, j: the point of the line (a, b)
/// in it is p_m = (b_m s(a) - a_m s(b)) / (s(a) - s(b)) (m = i, j), s(q) = N . (q - A), for
/// s(a) != s(b). In integers when N and A are dyadic (a plane through double points, its normal
/// a cross product of double differences), else in rationals; the same exact value either way.
class LinePlane {
 public:
  LinePlane(const std::array<mpq_class, 3>& N, const std::array<mpq_class, 3>& A, int i, int j)
      : N_(N), A_(A), i_(i), j_(j) {
    for (int m = 0; m < 3 && dyadic_; ++m) dyadic_ = Dyadic::of(N[m], Nd_[m]) && Dyadic::of(A[m], Ad_[m]);
    for (int m = 0; m < 3; ++m) {
      Ndd_[m] = dyadic_ ? Nd_[m].enclosure() : dd_interval(N[m]);
      Add_[m] = dyadic_ ? Ad_[m].enclosure() : dd_interval(A[m]);
    }
  }
  Pt2<mpq_class> meet(const Vec3& a, const Vec3& b) const {
    if (!dyadic_) {
      auto s = [&](const Vec3& q) { return mpq_class(N_[0] * (q[0] - A_[0]) + N_[1] * (q[1] - A_[1]) + N_[2] * (q[2] - A_[2])); };
      const mpq_class sa = s(a), sb = s(b), w = sa - sb;
      return {(b[i_] * sa - a[i_] * sb) / w, (b[j_] * sa - a[j_] * sb) / w};
    }
    auto s = [&](const Vec3& q) {
      Dyadic t = Nd_[0] * (Dyadic(q[0]) - Ad_[0]);
      for (int m = 1; m < 3; ++m) t = t + Nd_[m] * (Dyadic(q[m]) - Ad_[m]);
      return t;
    };
    const Dyadic sa = s(a), sb = s(b), w = sa - sb;
    return {quotient(Dyadic(b[i_]) * sa - Dyadic(a[i_]) * sb, w), quotient(Dyadic(b[j_]) * sa - Dyadic(a[j_]) * sb, w)};
  }
  /// The same point as certified double-double enclosures (dd_interval.h) from the doubles, no
  /// rational: false when the divisor's enclosure is not clear of zero.
  bool meet_dd(const Vec3& a, const Vec3& b, Pt2<DDInterval>& out) const {
    auto s = [&](const Vec3& q) {
      DDInterval t = Ndd_[0] * (DDInterval(q[0]) - Add_[0]);
      for (int m = 1; m < 3; ++m) t += Ndd_[m] * (DDInterval(q[m]) - Add_[m]);
      return t;
    };
    const DDInterval sa = s(a), sb = s(b), w = sa - sb;
    return divide(DDInterval(b[i_]) * sa - DDInterval(a[i_]) * sb, w, out[0]) &&
           divide(DDInterval(b[j_]) * sa - DDInterval(a[j_]) * sb, w, out[1]);
  }

 private:
  std::array<mpq_class, 3> N_, A_;
  std::array<DDInterval, 3> Ndd_, Add_;  // N and A as enclosures
  std::array<Dyadic, 3> Nd_{Dyadic(0.0), Dyadic(0.0), Dyadic(0.0)}, Ad_{Dyadic(0.0), Dyadic(0.0), Dyadic(0.0)};
  int i_, j_;
  bool dyadic_ = true;
};

}  // namespace vkd::exact_detail
