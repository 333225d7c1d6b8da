// Tests of the exact plane frame from doubles (reference/vkd/exact_frame.h, integers on a
// per-thread scratch) against PlaneFrame<mpq_class>::init on the vertices' rationals (the
// definition, in plain rational arithmetic): every field equal, on random triangles over a wide
// range of magnitudes, with zero coordinates, shared and repeated vertices, collinear and
// axis-aligned triangles, and ties between the largest normal components; exact_lift against the
// frame's rational lift, canonical form included.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vkd/exact_frame.h"

using namespace vkd;
using namespace vkd::exact_detail;
using Q = mpq_class;

namespace {

// A double with a random sign, mantissa and exponent in [lo, hi]; sometimes zero or a small integer.
double random_coordinate(std::mt19937_64& g, int lo, int hi) {
  std::uniform_int_distribution<int> kind(0, 9), e(lo, hi), small(-4, 4);
  std::uniform_real_distribution<double> f(0.5, 1);
  switch (kind(g)) {
    case 0: return 0.0;
    case 1: return double(small(g));
    default: return (g() & 1 ? -1 : 1) * std::ldexp(f(g), e(g));
  }
}

void require_same(const Triangle& t) {
  CAPTURE(t[0][0], t[0][1], t[0][2], t[1][0], t[1][1], t[1][2], t[2][0], t[2][1], t[2][2]);
  PlaneFrame<Q> want, got;
  const std::array<std::array<Q, 3>, 3> q = {{{Q(t[0][0]), Q(t[0][1]), Q(t[0][2])},
                                              {Q(t[1][0]), Q(t[1][1]), Q(t[1][2])},
                                              {Q(t[2][0]), Q(t[2][1]), Q(t[2][2])}}};
  const bool w = want.init(q), h = exact_frame(t, got);
  REQUIRE(w == h);
  if (!w) return;
  REQUIRE(got.k == want.k);
  REQUIRE(got.i == want.i);
  REQUIRE(got.j == want.j);
  for (int m = 0; m < 3; ++m) {
    REQUIRE(got.A[m] == want.A[m]);
    REQUIRE(got.N[m] == want.N[m]);
  }
  REQUIRE(got.alpha == want.alpha);
  REQUIRE(got.beta == want.beta);
  REQUIRE(got.gamma == want.gamma);
  // Canonical: the same representation, not only the same value.
  REQUIRE(got.gamma.get_den() == want.gamma.get_den());
}

}  // namespace

TEST_CASE("exact_frame equals the rational frame of the vertices", "[exact_frame]") {
  std::mt19937_64 g(20261222);
  for (auto [lo, hi] : {std::pair{-3, 3}, std::pair{-60, 60}, std::pair{-1070, 1000}}) {
    for (int trial = 0; trial < 400; ++trial) {
      Triangle t;
      for (auto& p : t)
        for (double& c : p) c = random_coordinate(g, lo, hi);
      require_same(t);
      // Near copies: shared vertices, a repeated vertex, an axis-aligned plane, collinear points.
      Triangle s = t;
      s[2] = s[0];
      require_same(s);
      s = t;
      s[1][2] = s[0][2], s[2][2] = s[0][2];
      require_same(s);
      s = t;
      for (int m = 0; m < 3; ++m) s[2][m] = 2 * s[1][m] - s[0][m];  // often exactly collinear
      require_same(s);
    }
  }
  // Ties between |N_m|: the first largest wins in both.
  require_same({Vec3{0, 0, 0}, Vec3{1, 0, 1}, Vec3{0, 1, 1}});   // N = (-1, -1, 1)
  require_same({Vec3{0, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 1}});   // N = (1, -1, 1)
  require_same({Vec3{0, 0, 0}, Vec3{0, 0, 0}, Vec3{0, 0, 0}});   // degenerate
}

TEST_CASE("exact_lift equals the rational frame's lift", "[exact_frame]") {
  // Points of power-of-two denominators (doubles, sums and differences of two doubles: the box's
  // bounds x +- h) and others (the fallback), on the frames of random triangles over a wide range.
  std::mt19937_64 g(20261223);
  int lifted = 0;
  for (auto [lo, hi] : {std::pair{-3, 3}, std::pair{-60, 60}, std::pair{-300, 300}}) {
    for (int trial = 0; trial < 400; ++trial) {
      Triangle t;
      for (auto& p : t)
        for (double& c : p) c = random_coordinate(g, lo, hi);
      PlaneFrame<Q> f;
      FrameIntegers ints;
      if (!exact_frame(t, f, &ints)) continue;
      for (int k = 0; k < 4; ++k) {
        Pt2<Q> q;
        for (auto& c : q) {
          c = Q(random_coordinate(g, lo, hi));
          if (k == 1) c += Q(random_coordinate(g, lo, hi));
          if (k == 2) c -= Q(random_coordinate(g, lo, hi));
          if (k == 3 && (g() & 1)) c /= 3;  // not a power of two: f.lift's own path
        }
        CAPTURE(trial, k, q[0].get_str(), q[1].get_str());
        const std::array<Q, 3> want = f.lift(q), got = exact_lift(f, ints, q);
        for (int m = 0; m < 3; ++m) {
          REQUIRE(got[std::size_t(m)] == want[std::size_t(m)]);
          REQUIRE(got[std::size_t(m)].get_den() == want[std::size_t(m)].get_den());
        }
        ++lifted;
      }
    }
  }
  CHECK(lifted > 3000);
}
