// Tests of the double-double numbers (double_double.h) against exact rationals: TwoSum and
// TwoProduct are error-free, and +, -, *, /, sqrt are accurate to about 2^-100 relative.
#include <catch2/catch.hpp>
#include <gmpxx.h>

#include <random>

#include "vkd/double_double.h"

using vkd::DD;

namespace {
mpq_class q(const DD& a) { return mpq_class(a.hi) + mpq_class(a.lo); }
bool close(const mpq_class& got, const mpq_class& want, double rel) {
  mpq_class d = abs(got - want), w = abs(want);
  return d <= mpq_class(rel) * w;
}
}  // namespace

TEST_CASE("double-double: error-free transformations and accurate arithmetic against rationals", "[double-double]") {
  std::mt19937_64 g(6);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-60, 60);
  for (int i = 0; i < 2000; ++i) {
    const double a = std::ldexp(u(g), e(g)), b = std::ldexp(u(g), e(g));
    if (a == 0 || b == 0) continue;
    CHECK(q(DD::two_sum(a, b)) == mpq_class(a) + mpq_class(b));
    CHECK(q(DD::two_prod(a, b)) == mpq_class(a) * mpq_class(b));
    const DD x = DD::two_sum(a, std::ldexp(b, -60)), y = DD::two_prod(b, 1 + std::ldexp(1.0, -30));
    const mpq_class X = q(x), Y = q(y);
    CHECK(close(q(x + y), X + Y, 0x1p-100) == true);
    CHECK(close(q(x * y), X * Y, 0x1p-100));
    CHECK(close(q(x / y), X / Y, 0x1p-100));
    if (X > 0) {
      const DD s = sqrt(x);
      CHECK(close(q(s) * q(s), X, 0x1p-98));
    }
  }
  // the cancellation closed-form meets next to a box face: 1 - u^2 with u = 1 - 2^-40
  const DD v = DD(1) - DD(0x1p-40);
  const mpq_class want = (1 - q(v)) * (1 + q(v));
  CHECK(close(q((DD(1) - v) * (DD(1) + v)), want, 0x1p-100));
}
