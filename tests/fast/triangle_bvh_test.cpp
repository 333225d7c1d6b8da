// TriangleBvh: its polytope query returns every triangle that meets the polytope (brute force:
// each triangle clipped by every half-space and the box), on random soups and random views'
// hulls; view_hull holds the viewpoint and the box and no point beyond either.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "fast/triangle_bvh.h"

using namespace vkd;
using fast::HalfSpace;

namespace {

// True when the triangle keeps a point after clipping by every half-space (Sutherland-Hodgman),
// the planes of `hs` taken with a small slack inward-out (so that touching counts as meeting).
bool meets(const Triangle& t, const std::vector<HalfSpace>& hs) {
  std::vector<Vec3> p(t.begin(), t.end()), q;
  for (const HalfSpace& h : hs) {
    q.clear();
    const double slack = 1e-12 * (std::fabs(h.d) + 1);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 &a = p[i], &b = p[(i + 1) % p.size()];
      const double fa = dot(h.n, a) + h.d + slack, fb = dot(h.n, b) + h.d + slack;
      if (fa >= 0) q.push_back(a);
      if ((fa >= 0) != (fb >= 0)) q.push_back(a + (fa / (fa - fb)) * (b - a));
    }
    p.swap(q);
    if (p.empty()) return false;
  }
  return true;
}

std::vector<HalfSpace> box_planes(const Vec3& lo, const Vec3& hi) {
  std::vector<HalfSpace> out;
  for (int m = 0; m < 3; ++m) {
    Vec3 n{0, 0, 0};
    n[m] = 1, out.push_back({n, -lo[m]});
    n[m] = -1, out.push_back({n, hi[m]});
  }
  return out;
}

}  // namespace

TEST_CASE("TriangleBvh::in_polytope lists every triangle meeting a view's hull", "[fast][bvh]") {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-10, 10), s(-0.8, 0.8);
  std::vector<Triangle> tris;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 c{u(g), u(g), u(g)};
    tris.push_back({{c, c + Vec3{s(g), s(g), s(g)}, c + Vec3{s(g), s(g), s(g)}}});
  }
  const fast::TriangleBvh bvh(tris);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 x{u(g) / 2, u(g) / 2, u(g) / 2}, h{1 + s(g), 1 + s(g), 1 + s(g)};
    const Vec3 v = trial % 5 == 0 ? x + Vec3{0.1, -0.2, 0.3} : Vec3{3 * u(g), 3 * u(g), 3 * u(g)};  // inside the box, or anywhere
    const Vec3 lo = x - h, hi = x + h;
    const std::vector<HalfSpace> hull = fast::view_hull(v, lo, hi);
    Vec3 blo = lo, bhi = hi;
    for (int m = 0; m < 3; ++m) blo[m] = std::min(blo[m], v[m]), bhi[m] = std::max(bhi[m], v[m]);
    const std::vector<std::size_t> got = bvh.in_polytope(hull, blo, bhi);
    CAPTURE(trial, v[0], v[1], v[2], x[0], x[1], x[2]);
    CHECK(std::is_sorted(got.begin(), got.end()));
    std::vector<HalfSpace> all = hull;
    for (const HalfSpace& b : box_planes(blo, bhi)) all.push_back(b);
    std::size_t meeting = 0;
    for (std::size_t t = 0; t < tris.size(); ++t)
      if (meets(tris[t], all)) {
        ++meeting;
        CAPTURE(t);
        CHECK(std::binary_search(got.begin(), got.end(), t));
      }
    // Not the whole bounding box of conv(v, B): the hull prunes (a loose bound, 4x the meeting set
    // plus the triangles near the box).
    CHECK(got.size() <= 4 * meeting + 60);
  }
}

TEST_CASE("view_hull holds the viewpoint and the box, and nothing beyond them", "[fast][bvh]") {
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-5, 5), w(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 lo{-1, -2, -0.5}, hi{1.5, 1, 0.5};
    const Vec3 v = trial % 4 == 0 ? Vec3{0.2, 0.1, 0} : Vec3{u(g), u(g), u(g)};
    const auto H = fast::view_hull(v, lo, hi);
    auto inside = [&](const Vec3& p, double tol) {
      for (const auto& h : H)
        if (dot(h.n, p) + h.d < -tol * (1 + std::fabs(h.d))) return false;
      return true;
    };
    CAPTURE(trial, v[0], v[1], v[2]);
    CHECK(inside(v, 1e-12));
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner{c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
      CHECK(inside(corner, 1e-12));
      // A point on the far side of the corner from v, outside the box: beyond the hull unless it
      // is between v and the box (then it is in the box's shadow volume only if v is behind it).
      const Vec3 beyond = corner + 0.5 * (corner - v);
      bool in_box = true;
      for (int m = 0; m < 3; ++m) in_box = in_box && beyond[m] >= lo[m] && beyond[m] <= hi[m];
      if (!in_box) CHECK_FALSE(inside(beyond, -1e-12));
    }
    // Convex combinations of v and the corners lie inside.
    for (int i = 0; i < 20; ++i) {
      const double t = w(g);
      const Vec3 b{lo[0] + w(g) * (hi[0] - lo[0]), lo[1] + w(g) * (hi[1] - lo[1]), lo[2] + w(g) * (hi[2] - lo[2])};
      CHECK(inside(v + t * (b - v), 1e-12));
    }
  }
}
