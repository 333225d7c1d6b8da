// exact_number.h: exact sums of rational multiples of square roots, and their correct rounding.
#pragma once
#include <gmpxx.h>
#include <mpfr.h>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace vkd {

/// A rational known now by a certified enclosure lo <= c <= hi (two MPFR numbers) and exactly on
/// demand: `exact()` runs the given computation once (thread-safe) and keeps its result. It may
/// also have a tighter enclosure on demand: `refine()` runs the given refinement once
/// (thread-safe), which writes an enclosure at kRefinePrecision bits; lo() and hi() then give it.
class DeferredRational {
 public:
  static constexpr mpfr_prec_t kRefinePrecision = 192;
  using Refine = std::function<void(mpfr_ptr lo, mpfr_ptr hi)>;
  DeferredRational(mpfr_srcptr lo, mpfr_srcptr hi, std::function<mpq_class()> compute);
  DeferredRational(mpfr_srcptr lo, mpfr_srcptr hi, Refine refine, std::function<mpq_class()> compute);
  ~DeferredRational();
  DeferredRational(const DeferredRational&) = delete;
  DeferredRational& operator=(const DeferredRational&) = delete;
  mpfr_srcptr lo() const { return refined_.load(std::memory_order_acquire) ? rlo_ : lo_; }
  mpfr_srcptr hi() const { return refined_.load(std::memory_order_acquire) ? rhi_ : hi_; }
  /// Computes the tighter enclosure if there is one and it is not there yet: true when it did.
  bool refine() const;
  const mpq_class& exact() const;

 private:
  mpfr_t lo_, hi_;
  Refine refine_;
  mutable mpfr_t rlo_, rhi_;  // the refined enclosure (initialized only with a refinement)
  mutable std::once_flag refine_once_;
  mutable std::atomic<bool> refined_{false};
  std::function<mpq_class()> compute_;
  mutable std::once_flag once_;
  mutable mpq_class value_;
};

/// Whether q is exactly a double: a numerator of at most 53 bits over a power of two within the
/// double range (every input double, and zero).
inline bool is_double(const mpq_class& q) {
  return mpz_sizeinbase(q.get_num_mpz_t(), 2) <= 53 && mpz_popcount(q.get_den_mpz_t()) == 1 &&
         mpz_sizeinbase(q.get_den_mpz_t(), 2) <= 1000;
}

/// |v| of a rational vector v as  scale sqrt(radicand):  the reduced integer radicand (small
/// square factors removed) and the rational scale that SqrtSum::add_times_norm would compute for
/// v, once, for a plane normal shared by many pieces. radicand is 0 when v = 0.
struct ReducedNorm {
  mpz_class radicand;
  mpq_class scale;
};
ReducedNorm reduced_norm(const mpq_class v[3]);

/// An exact non-negative real  sum_m c_m sqrt(m)  with rational c_m >= 0 and integer radicands
/// m >= 1 (small square factors removed). Every factor and area vkd computes is of this form: each
/// planar piece contributes (rational) x |N| where N is its plane's rational normal.
class SqrtSum {
 public:
  /// Adds c sqrt(r) for rational c >= 0 and rational r >= 0 (r is reduced to an integer radicand).
  void add(const mpq_class& c, const mpq_class& r);
  /// Adds c |v| for the rational vector v (its Euclidean length, exactly as a radical).
  void add_times_norm(const mpq_class& c, const mpq_class v[3]);
  /// Adds m c |v| for an exact rational m > 0 and a rational c >= 0 known by its enclosure: c is
  /// computed exactly only when the enclosures do not decide a rounding, or when an exact
  /// comparison (==, termwise_le, terms(), an undecided is_zero()) asks for it.
  void add_times_norm(const mpq_class& m, std::shared_ptr<const DeferredRational> c, const mpq_class v[3]);
  /// The same two, with |v| given by reduced_norm(v): the very same terms.
  void add_times_norm(const mpq_class& c, const ReducedNorm& n);
  void add_times_norm(const mpq_class& m, std::shared_ptr<const DeferredRational> c, const ReducedNorm& n);
  void add(const SqrtSum& o);
  bool is_zero() const;
  /// Coefficient-wise <= : a sufficient (not necessary) exact test of  this <= o.
  bool termwise_le(const SqrtSum& o) const;
  bool operator==(const SqrtSum& o) const {
    materialize();
    o.materialize();
    return terms_ == o.terms_;
  }
  bool operator!=(const SqrtSum& o) const { return !(*this == o); }
  const std::map<mpz_class, mpq_class>& terms() const {
    materialize();
    return terms_;
  }

  /// The exact value correctly rounded to the nearest double (intervals in MPFR, refined until
  /// both ends round alike; deferred terms enter by their enclosures first, and are computed
  /// exactly only if those do not decide). \warning exactness ends here: this is the one rounding.
  double to_double() const;
  /// The exact value correctly rounded to `digits` significant decimal digits (1..100), as a JSON
  /// number "d.ddde-N". Computed by MPFR interval bounds refined until both ends agree.
  std::string to_decimal(int digits) const;
  /// A lower and upper double bound.
  void bounds(double& lo, double& hi) const;

 private:
  struct Deferred {
    mpz_class radicand;  // reduced, as the keys of terms_
    mpq_class m;         // exact multiplier (> 0), the radicand's square factors included
    std::shared_ptr<const DeferredRational> c;
  };
  void materialize() const;  // moves every deferred term into terms_, exactly
  bool refine_deferred() const;  // refines every deferred term's enclosure: true when any changed
  // Both are mutable: materializing changes the representation, never the value.
  mutable std::map<mpz_class, mpq_class> terms_;
  mutable std::vector<Deferred> deferred_;
  friend struct SqrtSumEval;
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
