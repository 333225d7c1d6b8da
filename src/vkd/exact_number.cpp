#include "vkd/exact_number.h"

#include <mpfr.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace vkd {

namespace {

// Removes square factors p^2 of small primes from n (n > 0), multiplying them into s.
void reduce_radicand(mpz_class& n, mpz_class& s) {
  // The primes below 200 in groups whose products fit an unsigned long: one remainder of n per
  // group tells which of its primes divide n at all (most do not), and only those are tried.
  // Dividing n by p^2 does not change whether another prime divides it, so the group's remainder
  // stays valid; the primes are tried in increasing order as one by one before: the same n, s.
  struct Group {
    unsigned long product = 1;
    std::vector<unsigned long> primes;
  };
  static const std::vector<Group> groups = [] {
    std::vector<unsigned long> p;
    for (unsigned long c = 2; c < 200; ++c) {
      bool prime = true;
      for (unsigned long d : p)
        if (c % d == 0) prime = false;
      if (prime) p.push_back(c);
    }
    std::vector<Group> g(1);
    for (unsigned long q : p) {
      if (g.back().product > ~0UL / q) g.emplace_back();
      g.back().product *= q;
      g.back().primes.push_back(q);
    }
    return g;
  }();
  // Powers of 4 are common (inputs are binary fractions): strip them first.
  mp_bitcnt_t z = mpz_scan1(n.get_mpz_t(), 0);
  if (z >= 2) {
    mp_bitcnt_t even = z & ~mp_bitcnt_t(1);
    n >>= even;
    s <<= even / 2;
  }
  for (const Group& g : groups) {
    const unsigned long rem = mpz_fdiv_ui(n.get_mpz_t(), g.product);
    for (unsigned long p : g.primes) {
      if (rem % p != 0) continue;  // p does not divide n, so neither does p^2
      const unsigned long p2 = p * p;
      while (mpz_divisible_ui_p(n.get_mpz_t(), p2)) {
        mpz_divexact_ui(n.get_mpz_t(), n.get_mpz_t(), p2);
        s *= p;
      }
    }
  }
  mpz_class r;
  if (mpz_perfect_square_p(n.get_mpz_t())) {
    mpz_sqrt(r.get_mpz_t(), n.get_mpz_t());
    s *= r;
    n = 1;
  }
}

struct Mpfr {
  mpfr_t v;
  explicit Mpfr(mpfr_prec_t p) { mpfr_init2(v, p); }
  ~Mpfr() { mpfr_clear(v); }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;
};

}  // namespace

// lo <= value <= hi at precision p (every exact term is >= 0, so directed roundings bound the
// sum; a deferred term m c sqrt(n) enters by its enclosure of c, whatever its sign).
struct SqrtSumEval {
  static void run(const SqrtSum& s, mpfr_prec_t p, Mpfr& lo, Mpfr& hi);
};

namespace {

void eval(const std::map<mpz_class, mpq_class>& terms, mpfr_prec_t p, Mpfr& lo, Mpfr& hi) {
  mpfr_set_zero(lo.v, 1);
  mpfr_set_zero(hi.v, 1);
  Mpfr a(p), b(p);
  for (const auto& [m, c] : terms) {
    for (int dir = 0; dir < 2; ++dir) {
      mpfr_rnd_t r = dir == 0 ? MPFR_RNDD : MPFR_RNDU;
      mpfr_set_z(a.v, m.get_mpz_t(), r);
      mpfr_sqrt(a.v, a.v, r);
      mpfr_set_q(b.v, c.get_mpq_t(), r);
      mpfr_mul(a.v, a.v, b.v, r);
      Mpfr& acc = dir == 0 ? lo : hi;
      mpfr_add(acc.v, acc.v, a.v, r);
    }
  }
}

}  // namespace

void SqrtSumEval::run(const SqrtSum& s, mpfr_prec_t p, Mpfr& lo, Mpfr& hi) {
  eval(s.terms_, p, lo, hi);
  Mpfr sl(p), sh(p), ml(p), mh(p), t(p);
  for (const auto& d : s.deferred_) {
    mpfr_set_z(sl.v, d.radicand.get_mpz_t(), MPFR_RNDD);
    mpfr_sqrt(sl.v, sl.v, MPFR_RNDD);
    mpfr_set_z(sh.v, d.radicand.get_mpz_t(), MPFR_RNDU);
    mpfr_sqrt(sh.v, sh.v, MPFR_RNDU);
    mpfr_set_q(ml.v, d.m.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(mh.v, d.m.get_mpq_t(), MPFR_RNDU);
    // lower bound of m c sqrt(n) with m, sqrt(n) > 0 and c >= c_lo
    const bool lpos = mpfr_sgn(d.c->lo()) >= 0;
    mpfr_mul(t.v, lpos ? ml.v : mh.v, d.c->lo(), MPFR_RNDD);
    mpfr_mul(t.v, t.v, lpos ? sl.v : sh.v, MPFR_RNDD);
    mpfr_add(lo.v, lo.v, t.v, MPFR_RNDD);
    const bool hpos = mpfr_sgn(d.c->hi()) >= 0;
    mpfr_mul(t.v, hpos ? mh.v : ml.v, d.c->hi(), MPFR_RNDU);
    mpfr_mul(t.v, t.v, hpos ? sh.v : sl.v, MPFR_RNDU);
    mpfr_add(hi.v, hi.v, t.v, MPFR_RNDU);
  }
}

DeferredRational::DeferredRational(mpfr_srcptr lo, mpfr_srcptr hi, std::function<mpq_class()> compute)
    : compute_(std::move(compute)) {
  mpfr_init2(lo_, mpfr_get_prec(lo));
  mpfr_init2(hi_, mpfr_get_prec(hi));
  mpfr_set(lo_, lo, MPFR_RNDD);
  mpfr_set(hi_, hi, MPFR_RNDU);
}

DeferredRational::DeferredRational(mpfr_srcptr lo, mpfr_srcptr hi, Refine refine, std::function<mpq_class()> compute)
    : DeferredRational(lo, hi, std::move(compute)) {
  refine_ = std::move(refine);
  mpfr_init2(rlo_, kRefinePrecision);
  mpfr_init2(rhi_, kRefinePrecision);
}

DeferredRational::~DeferredRational() {
  mpfr_clear(lo_);
  mpfr_clear(hi_);
  if (refine_) {
    mpfr_clear(rlo_);
    mpfr_clear(rhi_);
  }
}

bool DeferredRational::refine() const {
  if (!refine_ || refined_.load(std::memory_order_acquire)) return false;
  bool did = false;
  std::call_once(refine_once_, [&] {
    refine_(rlo_, rhi_);
    refined_.store(true, std::memory_order_release);
    did = true;
  });
  return did;
}

const mpq_class& DeferredRational::exact() const {
  std::call_once(once_, [&] { value_ = compute_(); });
  return value_;
}

void SqrtSum::materialize() const {
  for (const auto& d : deferred_) {
    const mpq_class& c = d.c->exact();
    if (c < 0) throw std::logic_error("SqrtSum: negative deferred term");
    if (c != 0) terms_[d.radicand] += d.m * c;
  }
  deferred_.clear();
}

bool SqrtSum::refine_deferred() const {
  bool any = false;
  for (const auto& d : deferred_) any = d.c->refine() || any;
  return any;
}

bool SqrtSum::is_zero() const {
  auto undecided = [&] {
    for (const auto& d : deferred_)
      if (mpfr_sgn(d.c->lo()) <= 0) return true;  // the enclosure does not show it positive
    return false;
  };
  if (undecided() && !(refine_deferred() && !undecided())) materialize();  // decide exactly
  return terms_.empty() && deferred_.empty();
}

ReducedNorm reduced_norm(const mpq_class v[3]) {
  // sqrt(a/b) = sqrt(a b) / b
  mpq_class r;
  if (mpz_popcount(v[0].get_den_mpz_t()) == 1 && mpz_popcount(v[1].get_den_mpz_t()) == 1 &&
      mpz_popcount(v[2].get_den_mpz_t()) == 1) {
    // Denominators 2^e_m (a plane normal of double inputs): r = sum (a_m 2^(e - e_m))^2 / 2^2e
    // with e = max e_m, in integers, and the common powers of two cancelled: the canonical
    // rational that the sum of squares gives, without its gcds.
    long e = 0;
    long em[3];
    for (int m = 0; m < 3; ++m) em[m] = long(mpz_scan1(v[m].get_den_mpz_t(), 0)), e = std::max(e, em[m]);
    mpz_class& S = r.get_num();
    mpz_class t;
    for (int m = 0; m < 3; ++m) {
      mpz_mul_2exp(t.get_mpz_t(), v[m].get_num_mpz_t(), mp_bitcnt_t(e - em[m]));
      mpz_addmul(S.get_mpz_t(), t.get_mpz_t(), t.get_mpz_t());
    }
    if (S != 0) {
      const long z = std::min(long(mpz_scan1(S.get_mpz_t(), 0)), 2 * e);
      mpz_tdiv_q_2exp(S.get_mpz_t(), S.get_mpz_t(), mp_bitcnt_t(z));
      mpz_set_ui(r.get_den_mpz_t(), 1);
      mpz_mul_2exp(r.get_den_mpz_t(), r.get_den_mpz_t(), mp_bitcnt_t(2 * e - z));
    }
  } else {
    r = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  }
  ReducedNorm out;
  if (r == 0) return out;  // radicand 0
  out.radicand = r.get_num() * r.get_den();
  mpz_class s = 1;
  reduce_radicand(out.radicand, s);
  out.scale = mpq_class(s, r.get_den());
  out.scale.canonicalize();
  return out;
}

void SqrtSum::add_times_norm(const mpq_class& m, std::shared_ptr<const DeferredRational> c, const mpq_class v[3]) {
  add_times_norm(m, std::move(c), reduced_norm(v));
}

void SqrtSum::add_times_norm(const mpq_class& m, std::shared_ptr<const DeferredRational> c, const ReducedNorm& n) {
  if (m <= 0) throw std::logic_error("SqrtSum: non-positive multiplier");
  if (n.radicand == 0) return;
  deferred_.push_back({n.radicand, m * n.scale, std::move(c)});
}

void SqrtSum::add_times_norm(const mpq_class& c, const ReducedNorm& n) {
  if (c < 0) throw std::logic_error("SqrtSum: negative term");
  if (c == 0 || n.radicand == 0) return;
  terms_[n.radicand] += c * n.scale;
}

double round_to_double(const mpq_class& q) {
  Mpfr v(53);
  mpfr_set_q(v.v, q.get_mpq_t(), MPFR_RNDN);
  return mpfr_get_d(v.v, MPFR_RNDN);
}

void SqrtSum::add(const mpq_class& c, const mpq_class& r) {
  if (c < 0 || r < 0) throw std::logic_error("SqrtSum: negative term");
  if (c == 0 || r == 0) return;
  // sqrt(a/b) = sqrt(a b) / b
  mpz_class n = r.get_num() * r.get_den();
  mpz_class s = 1;
  reduce_radicand(n, s);
  mpq_class coef = c * mpq_class(s, r.get_den());
  coef.canonicalize();
  terms_[n] += coef;
}

void SqrtSum::add_times_norm(const mpq_class& c, const mpq_class v[3]) { add_times_norm(c, reduced_norm(v)); }

void SqrtSum::add(const SqrtSum& o) {
  if (&o == this) {  // x.add(x): from a copy (the deferred list would grow while it is read)
    const SqrtSum copy = o;
    add(copy);
    return;
  }
  for (const auto& [m, c] : o.terms_) terms_[m] += c;
  deferred_.insert(deferred_.end(), o.deferred_.begin(), o.deferred_.end());
}

bool SqrtSum::termwise_le(const SqrtSum& o) const {
  materialize();
  o.materialize();
  for (const auto& [m, c] : terms_) {
    auto it = o.terms_.find(m);
    if (it == o.terms_.end() ? c > 0 : c > it->second) return false;
  }
  return true;
}

double SqrtSum::to_double() const {
  if (!deferred_.empty()) {  // first by the enclosures alone, then by the refined ones
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1 && !refine_deferred()) break;
      Mpfr lo(128), hi(128);
      SqrtSumEval::run(*this, 128, lo, hi);
      double a = mpfr_get_d(lo.v, MPFR_RNDN), b = mpfr_get_d(hi.v, MPFR_RNDN);
      if (a == b && mpfr_sgn(lo.v) >= 0) return a;
    }
    materialize();
  }
  if (terms_.empty()) return 0.0;
  for (mpfr_prec_t p = 128; p <= (1 << 20); p *= 2) {
    Mpfr lo(p), hi(p);
    eval(terms_, p, lo, hi);
    double a = mpfr_get_d(lo.v, MPFR_RNDN), b = mpfr_get_d(hi.v, MPFR_RNDN);
    if (a == b) return a;
  }
  throw std::runtime_error("SqrtSum::to_double: could not round (value on a rounding boundary?)");
}

void SqrtSum::bounds(double& lo_d, double& hi_d) const {
  Mpfr lo(128), hi(128);
  SqrtSumEval::run(*this, 128, lo, hi);
  lo_d = mpfr_get_d(lo.v, MPFR_RNDD);
  hi_d = mpfr_get_d(hi.v, MPFR_RNDU);
}

namespace {

// Both bounds rounded to `digits` significant decimal digits: true, with the JSON number in `out`,
// when they round alike (then so does every value between them).
bool same_decimal(const Mpfr& lo, const Mpfr& hi, int digits, std::string& out) {
  mpfr_exp_t elo, ehi;
  char* slo = mpfr_get_str(nullptr, &elo, 10, digits, lo.v, MPFR_RNDN);
  char* shi = mpfr_get_str(nullptr, &ehi, 10, digits, hi.v, MPFR_RNDN);
  std::string a(slo), b(shi);
  mpfr_free_str(slo);
  mpfr_free_str(shi);
  if (a != b || elo != ehi) return false;
  // a = d1 d2 ... dD, value = 0.d1d2... x 10^elo
  out = a.substr(0, 1);
  if (a.size() > 1) out += "." + a.substr(1);
  const long e = long(elo) - 1;
  if (e != 0) out += "e" + std::to_string(e);
  return true;
}

}  // namespace

std::string SqrtSum::to_decimal(int digits) const {
  if (digits < 1 || digits > 100) throw std::invalid_argument("digits must be in 1..100");
  const mpfr_prec_t p0 = 64 + mpfr_prec_t(digits * 3.33);
  std::string out;
  if (!deferred_.empty()) {  // first by the enclosures alone, then by the refined ones; else exactly
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1 && !refine_deferred()) break;
      Mpfr lo(p0), hi(p0);
      SqrtSumEval::run(*this, p0, lo, hi);
      if (mpfr_sgn(lo.v) > 0 && same_decimal(lo, hi, digits, out)) return out;
    }
    materialize();
  }
  if (terms_.empty()) return "0";
  for (mpfr_prec_t p = p0; p <= (1 << 20); p *= 2) {
    Mpfr lo(p), hi(p);
    eval(terms_, p, lo, hi);
    if (same_decimal(lo, hi, digits, out)) return out;
  }
  throw std::runtime_error("SqrtSum::to_decimal: could not round (value on a rounding boundary?)");
}

}  // namespace vkd
