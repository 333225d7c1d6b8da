// Tests of the certified double-double intervals (dd_interval.h) against exact rationals: every
// enclosure holds the exact result of exact operands inside the operands' enclosures (single
// operations, chains with cancellation, the degree-6 kernel integral of a simplex), and the
// radii stay near 2^-100 relative.
#include <catch2/catch.hpp>
#include <gmpxx.h>

#include <cmath>
#include <random>

#include "vkd/dd_interval.h"
#include "vkd/polygon_integral.h"

using vkd::DDInterval;

namespace {

mpq_class mid(const DDInterval& x) { return mpq_class(x.mid().hi) + mpq_class(x.mid().lo); }
bool holds(const DDInterval& x, const mpq_class& q) {
  const mpq_class r(x.rad());
  return mid(x) - r <= q && q <= mid(x) + r;
}
// The radius relative to the magnitude `scale` of what was computed.
double relative_radius(const DDInterval& x, const mpq_class& scale) { return x.rad() / std::fabs(scale.get_d()); }

// A random double with a random exponent in [-e, e] and either sign.
double random_double(std::mt19937_64& g, int e) {
  std::uniform_real_distribution<double> m(0.5, 1.0);
  std::uniform_int_distribution<int> x(-e, e), s(0, 1);
  return std::ldexp(s(g) ? m(g) : -m(g), x(g));
}

}  // namespace

TEST_CASE("DDInterval: each operation and chains of them hold the exact result", "[dd_interval]") {
  std::mt19937_64 g(20261218);
  for (int trial = 0; trial < 20000; ++trial) {
    const double a = random_double(g, 30), b = random_double(g, 30);
    const long p = 1 + long(g() % 97), q = 1 + long(g() % 89);
    CAPTURE(trial, a, b, p, q);
    const DDInterval A(a), B(b);
    const mpq_class qa(a), qb(b);
    REQUIRE(holds(A + B, qa + qb));
    REQUIRE(holds(A - B, qa - qb));
    REQUIRE(holds(A * B, qa * qb));
    // Inexact operands: a/p and b/q are enclosures (rounding of the division) of the rationals.
    const DDInterval Ap = A / DDInterval(p), Bq = B / DDInterval(q);
    const mpq_class ea = qa / p, eb = qb / q;
    REQUIRE(holds(Ap, ea));
    REQUIRE(holds(Bq, eb));
    REQUIRE(holds(Ap + Bq, ea + eb));
    REQUIRE(holds(Ap * Bq, ea * eb));
    REQUIRE(holds((Ap + Bq) - Ap, eb));  // cancellation: the radius of Ap + Bq carries over
    REQUIRE(holds((Ap * Bq) * (Ap - Bq), ea * eb * (ea - eb)));
    const DDInterval one(1);
    REQUIRE(holds((one - Ap) * (one + Ap), 1 - ea * ea));
    // radii near the double-double precision: a few 2^-100 of the magnitudes involved
    CHECK(relative_radius(Ap * Bq, ea * eb) < 0x1p-93);
    CHECK(relative_radius(Ap, ea) < 0x1p-95);
  }
}

TEST_CASE("DDInterval: the simplex kernel integral holds the exact rational one", "[dd_interval]") {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Kernel coordinates u = (p - x) / h of three points near a box far from the origin (x ~ 1e3,
    // h = 3: the divisions are inexact), in the simplex form of polygon_integral.h.
    const double x = 1000 + U(g), h = 3;
    std::array<vkd::Affine2<DDInterval>, 3> Ld;
    std::array<vkd::Affine2<mpq_class>, 3> Lq;
    for (int m = 0; m < 3; ++m) {
      double pt[3];
      for (double& c : pt) c = x + h * U(g);
      auto ud = [&](double c) { return (DDInterval(c) - DDInterval(x)) / DDInterval(h); };
      auto uq = [&](double c) -> mpq_class { return (mpq_class(c) - mpq_class(x)) / mpq_class(h); };
      Ld[m] = {ud(pt[0]), ud(pt[1]) - ud(pt[0]), ud(pt[2]) - ud(pt[0])};
      Lq[m] = {uq(pt[0]), uq(pt[1]) - uq(pt[0]), uq(pt[2]) - uq(pt[0])};
    }
    const DDInterval kd = vkd::simplex_kernel_integral(Ld);
    const mpq_class kq = vkd::simplex_kernel_integral(Lq);
    CAPTURE(trial, kq.get_d(), kd.mid().hi, kd.rad() * 1e30);
    REQUIRE(holds(kd, kq));
    if (kq != 0) {
      CHECK(kd.rad() < 1e-25);  // the integral is at most 1/2 (the simplex's area) times 1
      ++checked;
    }
  }
  CHECK(checked > 300);
}

TEST_CASE("DDInterval: exact zeros stay exact, and an inexact divisor is refused", "[dd_interval]") {
  const DDInterval z(0), a(0.1);
  CHECK(z * a == DDInterval(0));  // the kernel code skips exactly zero terms only
  CHECK(a * z + z == DDInterval(0));
  CHECK(z / DDInterval(3) == DDInterval(0));
  CHECK(a + z == a);
  CHECK_FALSE(a * DDInterval(3) / DDInterval(3) - a == DDInterval(0));  // inexact: a radius, not an exact zero
  CHECK_THROWS(a / (a / DDInterval(3)));
  CHECK_THROWS(a / z);
}

TEST_CASE("DDInterval: divide by an inexact divisor holds the exact quotient, and refuses a divisor near zero",
          "[dd_interval]") {
  std::mt19937_64 g(20261222);
  int divided = 0, refused = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double a = random_double(g, 30), b = random_double(g, 30);
    const long p = 1 + long(g() % 97), q = 1 + long(g() % 89);
    // Inexact operands (radii from the divisions), the divisor sometimes a difference that cancels
    // (b/q - c with c within a few ulps of b/q: a relative radius far above 2^-100, or zero inside).
    const DDInterval A = DDInterval(a) / DDInterval(p);
    DDInterval B = DDInterval(b) / DDInterval(q);
    mpq_class eb = mpq_class(b) / q;
    if (trial % 5 == 0) {
      const double c = std::nextafter(B.mid().hi, trial % 2 ? HUGE_VAL : -HUGE_VAL);
      B = B - DDInterval(c);
      eb -= c;
    } else if (trial % 7 == 3) {  // B - B: an enclosure of zero (midpoint 0, a radius): refused
      B = B - B;
      eb = 0;
    }
    const mpq_class ea = mpq_class(a) / p;
    CAPTURE(trial, a, b, p, q, B.mid().hi, B.rad());
    REQUIRE(holds(A, ea));
    REQUIRE(holds(B, eb));
    DDInterval Q(7);
    if (eb == 0) {
      REQUIRE_FALSE(divide(A, B, Q));
      ++refused;
    } else if (divide(A, B, Q)) {
      ++divided;
      REQUIRE(B.rad() < 0.5 * std::fabs(B.mid().hi));
      REQUIRE(holds(Q, ea / eb));
      if (trial % 5 != 0) CHECK(relative_radius(Q, ea / eb) < 0x1p-93);
      // and a chain: (A / B) * B holds A's value
      REQUIRE(holds(Q * B, ea));
    } else {
      ++refused;
      REQUIRE(Q == DDInterval(7));  // unchanged
      REQUIRE_FALSE(B.rad() < 0.5 * std::fabs(B.mid().hi));
    }
  }
  CHECK(divided > 15000);
  CHECK(refused > 1000);
  // An enclosure that holds zero, or reaches within half its midpoint of it, is refused; an exact
  // divisor divides as operator/.
  DDInterval out;
  CHECK_FALSE(divide(DDInterval(1), DDInterval::around(vkd::DD(1e-31), 1e-30), out));
  CHECK_FALSE(divide(DDInterval(1), DDInterval::around(vkd::DD(1e-30), 0.5e-30), out));
  CHECK(divide(DDInterval(1), DDInterval::around(vkd::DD(1e-30), 0.4e-30), out));
  CHECK_FALSE(divide(DDInterval(1), DDInterval(0), out));
  REQUIRE(divide(DDInterval(1), DDInterval(3), out));
  CHECK(out == DDInterval(1) / DDInterval(3));
}

TEST_CASE("DDInterval: certainly_positive only when every value of the enclosure is positive", "[dd_interval]") {
  std::mt19937_64 g(23);
  std::uniform_real_distribution<double> U(-1, 1);
  int yes = 0, no = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double hi = std::ldexp(U(g), int(g() % 60) - 30);
    const double lo = std::ldexp(U(g), std::ilogb(hi == 0 ? 1.0 : hi) - 54);  // |lo| <= ulp(hi) / 2
    const vkd::DD m = vkd::DD::fast_two_sum(hi, lo);
    const double r = std::fabs(hi) * std::ldexp(std::fabs(U(g)), 1 - int(g() % 4));  // radii up to 2 |hi|
    const vkd::DDInterval x = vkd::DDInterval::around(m, r);
    const mpq_class low = mpq_class(m.hi) + mpq_class(m.lo) - mpq_class(r);
    CAPTURE(trial, hi, lo, r);
    if (x.certainly_positive()) {
      REQUIRE(low > 0);
      ++yes;
    } else {
      ++no;
    }
  }
  CHECK(yes > 2000);
  CHECK(no > 2000);
}
