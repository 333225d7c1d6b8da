// Tests of the pieces' integrals (reference/vkd/exact_piece.h): the double-double enclosure of
// a ring's kernel integral holds the exact rational value on random planes and polygons (tilted,
// far from the origin, rational vertices), and the deferred SqrtSum rounds exactly like the
// eager exact one at 17, 30 and 50 digits.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "vkd/exact_piece.h"

using namespace vkd;
using Q = mpq_class;

namespace {

bool holds(const DDInterval& x, const Q& q) {
  const Q m = Q(x.mid().hi) + Q(x.mid().lo), r(x.rad());
  return m - r <= q && q <= m + r;
}

// A random triangle's frame and a random polygon in it (projection coordinates, ccw), inside the
// box around the triangle's first vertex: vertices near a circle of radius 1/2 around it, with
// rational coordinates p/7 (so |u| <= 1/2 on every axis: the integrand is positive).
struct RandomPiece {
  std::shared_ptr<const ExactPieceGeometry> geom;
  std::shared_ptr<const PieceBox> box;
};
RandomPiece random_piece(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1, 1);
  const double far = std::uniform_int_distribution<int>(0, 1)(g) ? 1000.0 : 0.0;
  std::array<std::array<Q, 3>, 3> tri;
  for (auto& p : tri)
    for (auto& c : p) c = Q(far + 3 * U(g));
  PlaneFrame<Q> f;
  if (!f.init(tri)) return {};
  const std::array<Q, 3> x = tri[0];
  const std::array<Q, 3> invh{Q(1) / Q(3), Q(2, 5), Q(1) / Q(2)};
  std::vector<Pt2<Q>> ring;
  const int n = 3 + int(g() % 5);
  const Pt2<Q> c = f.project(tri[0]);
  for (int k = 0; k < n; ++k) {
    const double t = 6.283185307179586 * (k + 0.3 * U(g) + 0.5) / n;
    ring.push_back({c[0] + Q(long(std::lround(3.5 * std::cos(t))), 7), c[1] + Q(long(std::lround(3.5 * std::sin(t))), 7)});
  }
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  if (ring.size() < 3 || ring.front() == ring.back()) return {};
  Q a2 = 0;
  for (std::size_t k = 0; k < ring.size(); ++k) a2 += cross2(ring[0], ring[k], ring[(k + 1) % ring.size()]);
  if (a2 == 0) return {};
  if (a2 < 0) std::reverse(ring.begin(), ring.end());
  auto pf = std::make_shared<const PieceFrame>(f);
  return {std::make_shared<const ExactPieceGeometry>(ExactPieceGeometry{pf, {ring}, nullptr}), std::make_shared<const PieceBox>(x, invh)};
}

}  // namespace

TEST_CASE("exact pieces: the double-double enclosure holds the exact ring kernel integral", "[reference][piece]") {
  std::mt19937_64 g(99);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const RandomPiece p = random_piece(g);
    if (!p.geom) continue;
    const PieceFrame& pf = *p.geom->plane;
    const DDInterval k = ring_kernel_enclosure<DDInterval>(*p.geom, {pf.alpha_dd, pf.beta_dd, pf.gamma_dd}, p.box->x_dd,
                                                           p.box->invh_dd, [](const Q& q) { return dd_interval(q); });
    const Q exact = exact_ring_integral(p.geom->frame(), p.geom->rings, p.box->x, p.box->invh).kernel;
    CAPTURE(trial, exact.get_d(), k.mid().hi, k.rad() * 1e30);
    REQUIRE(holds(k, exact));
    CHECK(k.rad() <= 1e-22 * (1 + std::fabs(exact.get_d())));  // far from the origin the lift cancels ~1e3
    ++checked;
  }
  CHECK(checked > 250);
}

TEST_CASE("exact pieces: deferred and eager integrals round alike", "[reference][piece]") {
  std::mt19937_64 g(5);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const RandomPiece p = random_piece(g);
    if (!p.geom) continue;
    SqrtSum fd, ad, fe, ae;
    integrate_rings_deferred(p.geom, p.box, fd, ad);
    integrate_rings(p.geom->frame(), p.geom->rings, p.box->x, p.box->invh, fe, ae);
    CAPTURE(trial);
    for (int digits : {17, 30, 50}) {
      CHECK(fd.to_decimal(digits) == fe.to_decimal(digits));
      CHECK(ad.to_decimal(digits) == ae.to_decimal(digits));  // the area deferred, before == makes it exact
    }
    CHECK(fd.to_double() == fe.to_double());
    CHECK(ad.to_double() == ae.to_double());
    CHECK(ad == ae);
    CHECK(fd == fe);
    ++checked;
  }
  CHECK(checked > 40);
}

TEST_CASE("exact pieces: the double-double enclosure holds the exact area, holes included", "[reference][piece]") {
  std::mt19937_64 g(17);
  int checked = 0, positive = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const RandomPiece p = random_piece(g);
    if (!p.geom) continue;
    ExactPieceGeometry geom = *p.geom;
    if (trial % 2) {  // a hole: the outer ring shrunk by 1/3 towards the centroid of its first three vertices, reversed (clockwise)
      std::vector<Pt2<Q>> hole;
      const Pt2<Q>& o = geom.rings[0][0];
      const Pt2<Q> c{(o[0] + geom.rings[0][1][0] + geom.rings[0][2][0]) / 3, (o[1] + geom.rings[0][1][1] + geom.rings[0][2][1]) / 3};
      for (const auto& q : geom.rings[0]) hole.push_back({c[0] + (q[0] - c[0]) / 3, c[1] + (q[1] - c[1]) / 3});
      std::reverse(hole.begin(), hole.end());
      geom.rings.push_back(hole);
    }
    const DDInterval a2 = rings_area2(convert_rings<DDInterval>(geom, [](const Q& q) { return dd_interval(q); }));
    const Q exact = rings_area2(geom.rings);
    CAPTURE(trial, exact.get_d(), a2.mid().hi, a2.rad());
    REQUIRE(holds(a2, exact));
    // The same area by the closed form's own ring integral (add_ring), holes included.
    REQUIRE(exact == 2 * exact_ring_integral(geom.frame(), geom.rings, p.box->x, p.box->invh).area);
    REQUIRE(exact > 0);
    positive += a2.certainly_positive();
    ++checked;
  }
  CHECK(checked > 250);
  CHECK(positive == checked);  // areas of order 1 with radii ~1e-25: each one certain
}

TEST_CASE("exact pieces: dd_interval holds its rational, with the low part of the rational remainder", "[reference][piece]") {
  // The enclosure of a rational (double-double midpoint hi + lo, hi its truncated double and lo
  // that of q - hi, computed as one uncanonical fraction) holds q, and lo is the remainder's
  // truncated double computed in canonical rationals; quotients of doubles (the frames' alpha,
  // beta, gamma), tiny and huge magnitudes, negatives, exact doubles.
  std::mt19937_64 g(20261223);
  for (int trial = 0; trial < 4000; ++trial) {
    auto dbl = [&] { return std::ldexp(double(std::int64_t(g() % (1ull << 53)) - (1ll << 52)), int(g() % 120) - 90); };
    Q q = trial % 7 == 0 ? Q(dbl()) : Q(dbl()) / Q(dbl() == 0 ? 1.0 : dbl());
    if (trial % 11 == 0) q = Q(long(g() % 1000) + 1, long(g() % 997) + 2), q.canonicalize();
    if (!std::isfinite(q.get_d()) || q.get_d() == 0) continue;
    CAPTURE(trial, q.get_str());
    const DDInterval x = dd_interval(q);
    REQUIRE(holds(x, q));
    const double hi = q.get_d();
    const Q rest = q - Q(hi);
    CHECK(x.mid().hi + x.mid().lo == hi + rest.get_d());
    if (!is_double(q)) CHECK(Q(x.mid().hi) + Q(x.mid().lo) == Q(hi) + Q(rest.get_d()));
  }
}
