// exact_number.h: exact sums of rational multiples of square roots, and their correct rounding.
#pragma once
#include <gmpxx.h>

#include <map>
#include <string>

namespace vkd {

/// An exact non-negative real  sum_m c_m sqrt(m)  with rational c_m >= 0 and integer radicands
/// m >= 1 (small square factors removed). Every factor and area vkd computes is of this form: each
/// planar piece contributes (rational) x |N| where N is its plane's rational normal.
class SqrtSum {
 public:
  /// Adds c sqrt(r) for rational c >= 0 and rational r >= 0 (r is reduced to an integer radicand).
  void add(const mpq_class& c, const mpq_class& r);
  /// Adds c |v| for the rational vector v (its Euclidean length, exactly as a radical).
  void add_times_norm(const mpq_class& c, const mpq_class v[3]);
  void add(const SqrtSum& o);
  bool is_zero() const { return terms_.empty(); }
  /// Coefficient-wise <= : a sufficient (not necessary) exact test of  this <= o.
  bool termwise_le(const SqrtSum& o) const;
  bool operator==(const SqrtSum& o) const { return terms_ == o.terms_; }
  bool operator!=(const SqrtSum& o) const { return !(*this == o); }
  const std::map<mpz_class, mpq_class>& terms() const { return terms_; }

  /// The exact value correctly rounded to the nearest double (intervals in MPFR, refined until
  /// both ends round alike). \warning exactness ends here: this is the one rounding.
  double to_double() const;
  /// The exact value correctly rounded to `digits` significant decimal digits (1..100), as a JSON
  /// number "d.ddde-N". Computed by MPFR interval bounds refined until both ends agree.
  std::string to_decimal(int digits) const;
  /// A lower and upper double bound.
  void bounds(double& lo, double& hi) const;

 private:
  std::map<mpz_class, mpq_class> terms_;
};

/// A rational rounded to the nearest double (ties to even), via MPFR. (mpq_class::get_d()
/// truncates toward zero.) \warning exactness ends here.
double round_to_double(const mpq_class& q);

/// The rational value of a double, exactly.
inline mpq_class exact(double d) {
  mpq_class q(d);
  return q;
}

}  // namespace vkd
