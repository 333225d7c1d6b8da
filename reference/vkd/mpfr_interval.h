// mpfr_interval.h: closed intervals of MPFR numbers at a fixed precision, with outward (directed)
// rounding, so that every operation's result certainly contains the exact result of the exact
// operands. The significands live inside the object (MPFR's custom interface): no allocation.
// Used to evaluate the closed-form kernel integral of exact pieces as a certified enclosure
// (exact_piece.h); never to decide a predicate.
#pragma once
#include <gmpxx.h>
#include <mpfr.h>

namespace vkd {

template <int P>
class MpfrInterval {
 public:
  MpfrInterval() { init(); }
  MpfrInterval(long v) {  // exact for |v| < 2^P
    init();
    mpfr_set_si(&lo_, v, MPFR_RNDD);
    mpfr_set_si(&hi_, v, MPFR_RNDU);
  }
  explicit MpfrInterval(const mpq_class& q) {
    init();
    mpfr_set_q(&lo_, q.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(&hi_, q.get_mpq_t(), MPFR_RNDU);
  }
  MpfrInterval(const MpfrInterval& o) {
    init();
    mpfr_set(&lo_, &o.lo_, MPFR_RNDN);  // same precision: exact
    mpfr_set(&hi_, &o.hi_, MPFR_RNDN);
  }
  MpfrInterval& operator=(const MpfrInterval& o) {
    mpfr_set(&lo_, &o.lo_, MPFR_RNDN);
    mpfr_set(&hi_, &o.hi_, MPFR_RNDN);
    return *this;
  }

  mpfr_srcptr lo() const { return &lo_; }
  mpfr_srcptr hi() const { return &hi_; }

  friend MpfrInterval operator+(const MpfrInterval& a, const MpfrInterval& b) {
    MpfrInterval r;
    mpfr_add(&r.lo_, &a.lo_, &b.lo_, MPFR_RNDD);
    mpfr_add(&r.hi_, &a.hi_, &b.hi_, MPFR_RNDU);
    return r;
  }
  friend MpfrInterval operator-(const MpfrInterval& a, const MpfrInterval& b) {
    MpfrInterval r;
    mpfr_sub(&r.lo_, &a.lo_, &b.hi_, MPFR_RNDD);
    mpfr_sub(&r.hi_, &a.hi_, &b.lo_, MPFR_RNDU);
    return r;
  }
  friend MpfrInterval operator-(const MpfrInterval& a) {
    MpfrInterval r;
    mpfr_neg(&r.lo_, &a.hi_, MPFR_RNDN);  // negation is exact
    mpfr_neg(&r.hi_, &a.lo_, MPFR_RNDN);
    return r;
  }
  friend MpfrInterval operator*(const MpfrInterval& a, const MpfrInterval& b) {
    MpfrInterval r;
    const int al = mpfr_sgn(&a.lo_), ah = mpfr_sgn(&a.hi_), bl = mpfr_sgn(&b.lo_), bh = mpfr_sgn(&b.hi_);
    if (al >= 0 && bl >= 0) {  // both non-negative: the common case needs two products
      mpfr_mul(&r.lo_, &a.lo_, &b.lo_, MPFR_RNDD);
      mpfr_mul(&r.hi_, &a.hi_, &b.hi_, MPFR_RNDU);
    } else if (ah <= 0 && bh <= 0) {  // both non-positive
      mpfr_mul(&r.lo_, &a.hi_, &b.hi_, MPFR_RNDD);
      mpfr_mul(&r.hi_, &a.lo_, &b.lo_, MPFR_RNDU);
    } else if (al >= 0 && bh <= 0) {  // a >= 0 >= b
      mpfr_mul(&r.lo_, &a.hi_, &b.lo_, MPFR_RNDD);
      mpfr_mul(&r.hi_, &a.lo_, &b.hi_, MPFR_RNDU);
    } else if (ah <= 0 && bl >= 0) {  // a <= 0 <= b
      mpfr_mul(&r.lo_, &a.lo_, &b.hi_, MPFR_RNDD);
      mpfr_mul(&r.hi_, &a.hi_, &b.lo_, MPFR_RNDU);
    } else {  // some operand straddles zero: all four products
      MpfrInterval t;
      const __mpfr_struct* x[2] = {&a.lo_, &a.hi_};
      const __mpfr_struct* y[2] = {&b.lo_, &b.hi_};
      mpfr_set_inf(&r.lo_, 1);
      mpfr_set_inf(&r.hi_, -1);
      for (auto* u : x)
        for (auto* v : y) {
          mpfr_mul(&t.lo_, u, v, MPFR_RNDD);
          mpfr_mul(&t.hi_, u, v, MPFR_RNDU);
          mpfr_min(&r.lo_, &r.lo_, &t.lo_, MPFR_RNDD);
          mpfr_max(&r.hi_, &r.hi_, &t.hi_, MPFR_RNDU);
        }
    }
    return r;
  }
  /// Division by an interval that does not contain zero (here: positive integer constants).
  friend MpfrInterval operator/(const MpfrInterval& a, const MpfrInterval& b) {
    MpfrInterval inv;
    // 1/b, outward: b > 0 or b < 0 entirely
    mpfr_ui_div(&inv.lo_, 1, &b.hi_, MPFR_RNDD);
    mpfr_ui_div(&inv.hi_, 1, &b.lo_, MPFR_RNDU);
    return a * inv;
  }
  MpfrInterval& operator+=(const MpfrInterval& b) { return *this = *this + b; }
  MpfrInterval& operator-=(const MpfrInterval& b) { return *this = *this - b; }
  MpfrInterval& operator*=(const MpfrInterval& b) { return *this = *this * b; }
  MpfrInterval& operator/=(const MpfrInterval& b) { return *this = *this / b; }
  /// True only for two identical intervals: [0, 0] == 0 says "exactly zero", which lets the
  /// polynomial code skip terms that are exactly zero and nothing else.
  friend bool operator==(const MpfrInterval& a, const MpfrInterval& b) {
    return mpfr_equal_p(&a.lo_, &b.lo_) && mpfr_equal_p(&a.hi_, &b.hi_);
  }
  friend bool operator!=(const MpfrInterval& a, const MpfrInterval& b) { return !(a == b); }

 private:
  static constexpr int L = (P + GMP_NUMB_BITS - 1) / GMP_NUMB_BITS;
  mp_limb_t lo_limbs_[L], hi_limbs_[L];
  __mpfr_struct lo_, hi_;
  void init() {
    mpfr_custom_init(lo_limbs_, P);
    mpfr_custom_init(hi_limbs_, P);
    mpfr_custom_init_set(&lo_, MPFR_ZERO_KIND, 0, P, lo_limbs_);
    mpfr_custom_init_set(&hi_, MPFR_ZERO_KIND, 0, P, hi_limbs_);
  }
};

}  // namespace vkd
