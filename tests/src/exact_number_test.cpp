#include "vkd/exact_number.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>

using vkd::SqrtSum;

TEST_CASE("SqrtSum reduces radicands and combines like terms exactly", "[exact_number]") {
  SqrtSum a, b;
  a.add(mpq_class(1), mpq_class(8));  // 2 sqrt(2)
  b.add(mpq_class(2), mpq_class(2));
  REQUIRE(a == b);
  SqrtSum c;
  c.add(mpq_class(3, 4), mpq_class(9, 16));  // 3/4 * 3/4
  SqrtSum d;
  d.add(mpq_class(9, 16), mpq_class(1));
  REQUIRE(c == d);
}

TEST_CASE("SqrtSum takes out the square factors of every prime below 200", "[exact_number]") {
  // sqrt(k^2 m) = k sqrt(m) with k a product of prime powers below 200 (every group of the
  // reduction, both ends of each) and m square-free (some of those primes once, and primes above
  // 200, which stay): both ways written must give the same terms.
  const unsigned long small[] = {2, 3, 5, 7, 43, 47, 53, 97, 101, 139, 149, 151, 193, 197, 199};
  const unsigned long big[] = {211, 223, 1000003};
  std::srand(7);
  for (int trial = 0; trial < 200; ++trial) {
    mpz_class k = 1, m = 1;
    for (unsigned long p : small) {
      const int e = std::rand() % 4;  // p^e in k (so p^2e under the root)
      for (int i = 0; i < e; ++i) k *= p;
      if (std::rand() % 3 == 0) m *= p;
    }
    for (unsigned long q : big)
      if (std::rand() % 2) m *= q;
    CAPTURE(k.get_str(), m.get_str());
    SqrtSum a, b;
    a.add(mpq_class(1), mpq_class(k * k * m));
    b.add(mpq_class(k), mpq_class(m));
    REQUIRE(a == b);
  }
}

TEST_CASE("SqrtSum rounding is correct against independent values", "[exact_number]") {
  SqrtSum s;
  s.add(mpq_class(1), mpq_class(2));
  REQUIRE(s.to_double() == std::sqrt(2.0));  // sqrt is correctly rounded in IEEE arithmetic
  REQUIRE(s.to_decimal(30) == "1.41421356237309504880168872421");
  SqrtSum t;
  t.add(mpq_class(1, 3), mpq_class(1));
  REQUIRE(t.to_decimal(5) == "3.3333e-1");
  REQUIRE(t.to_double() == 1.0 / 3.0);
  SqrtSum z;
  REQUIRE(z.to_decimal(10) == "0");
  REQUIRE(z.to_double() == 0.0);
}

TEST_CASE("SqrtSum termwise comparison", "[exact_number]") {
  SqrtSum a, b;
  a.add(mpq_class(1), mpq_class(3));
  b.add(mpq_class(2), mpq_class(3));
  b.add(mpq_class(1), mpq_class(1));
  REQUIRE(a.termwise_le(b));
  REQUIRE_FALSE(b.termwise_le(a));
}

namespace {

// A deferred rational with an honest 192-bit enclosure of q, computed exactly on demand (counted).
std::shared_ptr<const vkd::DeferredRational> deferred(const mpq_class& q, int* calls) {
  mpfr_t lo, hi;
  mpfr_init2(lo, 192);
  mpfr_init2(hi, 192);
  mpfr_set_q(lo, q.get_mpq_t(), MPFR_RNDD);
  mpfr_set_q(hi, q.get_mpq_t(), MPFR_RNDU);
  auto d = std::make_shared<const vkd::DeferredRational>(lo, hi, [q, calls] {
    ++*calls;
    return q;
  });
  mpfr_clear(lo);
  mpfr_clear(hi);
  return d;
}

}  // namespace

TEST_CASE("SqrtSum deferred terms: the enclosure decides the rounding, else the exact value does", "[exact_number]") {
  const mpq_class v[3] = {3, 4, 0};  // |v| = 5
  int calls = 0;
  // 1/3 * 5 * (2/7): decided by the enclosure, never computed exactly
  SqrtSum a;
  a.add_times_norm(mpq_class(2, 7), deferred(mpq_class(1, 3), &calls), v);
  SqrtSum e;
  e.add(mpq_class(10, 21), 1);
  CHECK(a.to_double() == e.to_double());
  CHECK(a.to_decimal(30) == e.to_decimal(30));
  CHECK_FALSE(a.is_zero());
  CHECK(calls == 0);
  CHECK(a == e);  // an exact comparison computes it
  CHECK(calls == 1);
  // Just above the midpoint between 1 and the next double, by 2^-230: no 192-bit enclosure
  // decides the rounding, the exact value does (up, to 1 + 2^-52).
  mpq_class t = 1 + mpq_class(1) / (mpz_class(1) << 53) + mpq_class(1) / (mpz_class(1) << 230);
  const mpq_class one[3] = {1, 0, 0};
  calls = 0;
  SqrtSum b;
  b.add_times_norm(mpq_class(1), deferred(t, &calls), one);
  CHECK(b.to_double() == 1 + std::ldexp(1.0, -52));
  CHECK(calls == 1);
  // a deferred zero: is_zero decides exactly
  calls = 0;
  SqrtSum z;
  z.add_times_norm(mpq_class(1), deferred(0, &calls), one);
  CHECK(z.is_zero());
  CHECK(calls == 1);
  CHECK(z.to_double() == 0.0);
  // x.add(x) doubles
  SqrtSum d2 = a;
  d2.add(d2);
  SqrtSum e2;
  e2.add(mpq_class(20, 21), 1);
  CHECK(d2 == e2);
}

TEST_CASE("SqrtSum deferred terms: a refinable enclosure is refined before anything is computed exactly", "[exact_number]") {
  // c = 1 + 2^-53 + 2^-120: the first enclosure (width 2^-100) straddles the midpoint between 1
  // and the next double, the refined one (192 bits, exact here) does not; c = 1 + 2^-53 + 2^-230
  // needs the exact value even then.
  const mpq_class one[3] = {1, 0, 0};
  auto make = [](const mpq_class& q, double width, int* refines, int* calls) {
    mpfr_t lo, hi;
    mpfr_init2(lo, 192);
    mpfr_init2(hi, 192);
    mpfr_set_q(lo, q.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(hi, q.get_mpq_t(), MPFR_RNDU);
    mpfr_sub_d(lo, lo, width, MPFR_RNDD);
    mpfr_add_d(hi, hi, width, MPFR_RNDU);
    auto d = std::make_shared<const vkd::DeferredRational>(
        lo, hi,
        [q, refines](mpfr_ptr rlo, mpfr_ptr rhi) {
          ++*refines;
          mpfr_set_q(rlo, q.get_mpq_t(), MPFR_RNDD);
          mpfr_set_q(rhi, q.get_mpq_t(), MPFR_RNDU);
        },
        [q, calls] {
          ++*calls;
          return q;
        });
    mpfr_clear(lo);
    mpfr_clear(hi);
    return d;
  };
  const mpq_class e53 = mpq_class(1) / (mpz_class(1) << 53);
  int refines = 0, calls = 0;
  SqrtSum a;
  const mpq_class ca = 1 + e53 + mpq_class(1) / (mpz_class(1) << 120);
  a.add_times_norm(mpq_class(1), make(ca, std::ldexp(1.0, -100), &refines, &calls), one);
  CHECK(a.to_double() == 1 + std::ldexp(1.0, -52));
  CHECK(refines == 1);
  CHECK(calls == 0);
  CHECK(a.to_double() == 1 + std::ldexp(1.0, -52));  // refined once only
  CHECK(refines == 1);
  refines = calls = 0;
  SqrtSum b;
  const mpq_class cb = 1 + e53 + mpq_class(1) / (mpz_class(1) << 230);
  b.add_times_norm(mpq_class(1), make(cb, std::ldexp(1.0, -100), &refines, &calls), one);
  CHECK(b.to_decimal(17) == "1.0000000000000001");
  CHECK(b.to_double() == 1 + std::ldexp(1.0, -52));
  CHECK(refines == 1);
  CHECK(calls == 1);
  // a wide enclosure of a positive number: is_zero refines, never computes exactly
  refines = calls = 0;
  SqrtSum z;
  z.add_times_norm(mpq_class(1), make(mpq_class(1, 3), 1.0, &refines, &calls), one);
  CHECK_FALSE(z.is_zero());
  CHECK(refines == 1);
  CHECK(calls == 0);
}

TEST_CASE("reduced_norm: the integer path for power-of-two denominators equals the rational formula", "[exact_number]") {
  // |v| = scale sqrt(radicand) against SqrtSum::add(1, v . v) (the plain path: v . v in
  // rationals, reduced there), term for term, and scale^2 radicand = v . v exactly; on plane
  // normals of double inputs (denominators powers of two, integers, zeros, negatives) and on
  // general rationals (reduced_norm's other path).
  std::mt19937_64 g(20261223);
  int nonzero = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    mpq_class v[3];
    for (auto& c : v) {
      const int kind = int(g() % 5);
      if (kind == 0) c = 0;
      else if (kind < 4) c = mpq_class(std::ldexp(double(std::int64_t(g() % (1ull << 53)) - (1ll << 52)), -int(g() % 80)));
      else c = mpq_class(long(g() % 2001) - 1000, long(g() % 999) + 1), c.canonicalize();
    }
    CAPTURE(trial, v[0].get_str(), v[1].get_str(), v[2].get_str());
    const mpq_class r = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const vkd::ReducedNorm n = vkd::reduced_norm(v);
    SqrtSum a, b;
    a.add(1, r);
    b.add_times_norm(1, n);
    REQUIRE(a.terms() == b.terms());
    REQUIRE(n.scale * n.scale * mpq_class(n.radicand) == r);
    nonzero += r != 0;
  }
  CHECK(nonzero > 2000);
}
