// Tests of the exact line-plane meeting point (reference/vkd/line_plane.h): Dyadic arithmetic
// against rationals, and LinePlane::meet against the definition (the 3-D point on the line
// a + t (b - a) with N . (p - A) = 0, solved for t in rationals independently) on random
// double inputs over a wide range of magnitudes, for dyadic planes (through double points) and
// planes with non-dyadic coefficients (the rational path); the double-double enclosures
// (LinePlane::meet_dd, Dyadic::enclosure) against the exact values.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vkd/line_plane.h"

using namespace vkd;
using namespace vkd::exact_detail;
using Q = mpq_class;

namespace {

Q value(const Dyadic& d) {
  Q q(d.m);
  if (d.e > 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), mp_bitcnt_t(d.e));
  if (d.e < 0) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), mp_bitcnt_t(-d.e));
  return q;
}

// A double with a random sign, mantissa and exponent in [lo, hi].
double random_double(std::mt19937_64& g, int lo, int hi) {
  std::uniform_real_distribution<double> f(0.5, 1);
  std::uniform_int_distribution<int> e(lo, hi);
  const double v = std::ldexp(f(g), e(g));
  return (g() & 1) ? -v : v;
}

// The enclosure holds q.
bool holds(const DDInterval& x, const Q& q) {
  const Q m = Q(x.mid().hi) + Q(x.mid().lo), r(x.rad());
  return m - r <= q && q <= m + r;
}

}  // namespace

TEST_CASE("line_plane: dyadic sums, products and quotients equal the rationals'", "[reference][line_plane]") {
  std::mt19937_64 g(20261218);
  for (int trial = 0; trial < 2000; ++trial) {
    const double a = trial % 7 == 0 ? 0.0 : random_double(g, -1074 + 60, 1000), b = random_double(g, -200, 200);
    CAPTURE(trial, a, b);
    const Dyadic A(a), B(b);
    REQUIRE(value(A) == Q(a));
    REQUIRE(value(A + B) == Q(a) + Q(b));
    REQUIRE(value(A - B) == Q(a) - Q(b));
    REQUIRE(value(A * B) == Q(a) * Q(b));
    REQUIRE(quotient(A, B) == Q(a) / Q(b));
    Dyadic D(0.0);
    REQUIRE(Dyadic::of(Q(a) * Q(b), D));
    REQUIRE(value(D) == Q(a) * Q(b));
  }
  Dyadic D(0.0);
  CHECK_FALSE(Dyadic::of(Q(1, 3), D));
  CHECK(Dyadic::of(Q(3, 1024), D));
  CHECK(value(D) == Q(3, 1024));
}

TEST_CASE("line_plane: meet is the line's point in the plane, for dyadic and rational planes", "[reference][line_plane]") {
  std::mt19937_64 g(7);
  int dyadic = 0, rational = 0, enclosed = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int span = trial % 3 == 0 ? 40 : 4;  // some inputs over a wide range of magnitudes
    std::array<Q, 3> N, A;
    Vec3 a, b;
    for (int m = 0; m < 3; ++m) {
      N[m] = Q(random_double(g, -span, span)) * Q(random_double(g, -span, span));
      A[m] = Q(random_double(g, -span, span));
      a[m] = random_double(g, -span, span);
      b[m] = random_double(g, -span, span);
    }
    if (trial % 4 == 3) {  // not dyadic: the rational path
      N[trial % 3] /= 3;
      A[(trial + 1) % 3] = Q(1, 7);
    }
    const int i = trial % 3, j = (trial + 1 + trial / 3 % 2) % 3;
    if (i == j) continue;
    auto s = [&](const Vec3& q) { return Q(N[0] * (q[0] - A[0]) + N[1] * (q[1] - A[1]) + N[2] * (q[2] - A[2])); };
    if (s(a) == s(b)) continue;
    CAPTURE(trial, a[0], a[1], a[2], b[0], b[1], b[2], N[0].get_str(), N[1].get_str(), N[2].get_str());
    // p = a + t (b - a), N . (p - A) = 0: t = s(a) / (s(a) - s(b)).
    const Q t = s(a) / (s(a) - s(b));
    std::array<Q, 3> p;
    for (int m = 0; m < 3; ++m) p[m] = Q(a[m]) + t * (Q(b[m]) - Q(a[m]));
    REQUIRE(N[0] * (p[0] - A[0]) + N[1] * (p[1] - A[1]) + N[2] * (p[2] - A[2]) == 0);
    const LinePlane plane(N, A, i, j);
    const Pt2<Q> got = plane.meet(a, b);
    REQUIRE(got[0] == p[std::size_t(i)]);
    REQUIRE(got[1] == p[std::size_t(j)]);
    // The double-double enclosure from the doubles holds the exact point, to ~2^-100 relative
    // of the terms (or gives up, only where the divisor's enclosure is not clear of zero).
    Pt2<DDInterval> e;
    if (plane.meet_dd(a, b, e)) {
      ++enclosed;
      for (int m = 0; m < 2; ++m) {
        CAPTURE(m, e[m].mid().hi, e[m].mid().lo, e[m].rad());
        REQUIRE(holds(e[m], got[m]));
      }
    }
    bool all_dyadic = true;
    Dyadic D(0.0);
    for (int m = 0; m < 3; ++m) all_dyadic = all_dyadic && Dyadic::of(N[m], D) && Dyadic::of(A[m], D);
    (all_dyadic ? dyadic : rational) += 1;
  }
  CHECK(dyadic > 300);
  CHECK(rational > 100);
  CHECK(enclosed > 500);
}

TEST_CASE("line_plane: a dyadic's double-double enclosure holds it", "[reference][line_plane]") {
  std::mt19937_64 g(20261222);
  for (int trial = 0; trial < 3000; ++trial) {
    // products and sums of doubles: up to ~110 bits over exponents far apart
    const double a = random_double(g, -300, 300), b = random_double(g, -300, 300), c = random_double(g, -60, 60);
    const Dyadic D = trial % 3 == 0 ? Dyadic(a) : trial % 3 == 1 ? Dyadic(a) * Dyadic(b) : Dyadic(a) * Dyadic(b) + Dyadic(c);
    CAPTURE(trial, a, b, c);
    const DDInterval e = D.enclosure();
    REQUIRE(holds(e, value(D)));
    if (trial % 3 == 0) REQUIRE(e.rad() == 0);  // a double: exact
    CHECK(e.rad() <= std::ldexp(std::fabs(e.mid().hi), -100));
  }
  REQUIRE(Dyadic(0.0).enclosure() == DDInterval(0));
}
