// shadow_regions: the double-precision shadows of mc-cv against analytic shadows (a square
// occluder over a floor, central projection by hand), and the overlay's fragments against the
// areas of overlapping squares (inclusion-exclusion); budgets refuse as documented; with
// stop_at_view0, a sliver between observer shadows closes (float-split never splits it again);
// the pruned candidates (groups, a one-piece block's pyramid) cast the very same shadows.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "fast/embree_scene.h"
#include "fast/shadow_regions.h"
#include "fast/triangle_bvh.h"
#include "../test_util.h"
#include "vkd/split_visibility.h"

using namespace vkd;

namespace {

double ring3_area(const std::vector<Vec3>& r) {
  Vec3 s{0, 0, 0};
  for (std::size_t e = 1; e + 1 < r.size(); ++e) s = s + cross(r[e] - r[0], r[e + 1] - r[0]);
  return 0.5 * std::sqrt(dot(s, s));
}

// A piece in the plane z = 0 over the square [-1, 1]^2 (frame: projection on x, y).
ClippedPiece square_piece() {
  ClippedPiece p;
  p.frame.init({{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}}});
  p.ring = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const auto& q : p.ring) p.ring3.push_back(p.frame.lift(q));
  p.area = 4;
  return p;
}

std::vector<Vec3> square3(double x0, double y0, double x1, double y1) {
  return {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
}

}  // namespace

TEST_CASE("piece_shadows: a square occluder's shadow on a floor is its central projection", "[fast][shadows]") {
  // floor z = 0, square of half-size 1/8 at z = 3/2, viewpoint (0.1, -0.05, 3): the shadow is the
  // square scaled by 3 / (3 - 3/2) = 2 about the viewpoint's foot, i.e. [c - 1/4, c + 1/4]^2 with
  // c = v_xy + 2 (0 - v_xy) = -v_xy.
  std::vector<Triangle> tris = test::rect_z(-4, 4, -4, 4, 0);
  const auto occ = test::rect_z(-0.125, 0.125, -0.125, 0.125, 1.5);
  tris.insert(tris.end(), occ.begin(), occ.end());
  fast::EmbreeScene rays(tris);
  const fast::FastScene s{tris, rays};
  const KernelBox k{{0.5, 0.5, 0.5}};
  const Vec3 x{0, 0, 0}, v{0.1, -0.05, 3};
  const auto pieces = fast::box_pieces(s, k, x);
  REQUIRE(pieces.size() == 2);  // the floor's two triangles
  const auto sh = fast::piece_shadows(s, pieces, k, x, {v});
  double area = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    CHECK_FALSE(sh[i].whole);
    std::vector<fast::ShadowFragment> frags;
    REQUIRE(fast::shadow_overlay(pieces[i], sh[i], frags));
    for (const auto& f : frags) {
      std::vector<Vec3> r3;
      for (const auto& p : f.ring) r3.push_back(pieces[i].frame.lift(p));
      if (f.views.empty()) continue;
      CHECK(f.views == std::vector<std::uint32_t>{0});
      area += ring3_area(r3);
      for (const auto& p : r3) {  // inside [-v - 1/4, -v + 1/4]
        CHECK(std::fabs(p[0] + v[0]) <= 0.25 + 1e-14);
        CHECK(std::fabs(p[1] + v[1]) <= 0.25 + 1e-14);
      }
    }
  }
  CHECK(area == Approx(0.25).epsilon(1e-13));
  // Seen from below the floor's plane the occluder casts nothing (it is behind the receiver),
  // and seen edge-on (in the floor's plane) the pieces hold nothing.
  const auto below = fast::piece_shadows(s, pieces, k, x, {Vec3{0, 0, -2}});
  const auto edge_on = fast::piece_shadows(s, pieces, k, x, {Vec3{3, 0, 0}});
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    CHECK(below[i].rings.empty());
    CHECK(edge_on[i].rings.empty());
  }
  // A candidate budget of 0 makes every piece whole.
  const auto tight = fast::piece_shadows(s, pieces, k, x, {v}, fast::ShadowOptions{nullptr, 0});
  for (const auto& p : tight) CHECK(p.whole);
}

TEST_CASE("shadow_overlay: fragments partition the piece, labelled by inclusion-exclusion", "[fast][shadows]") {
  const ClippedPiece P = square_piece();
  struct Case {
    std::vector<std::vector<Vec3>> rings;
    std::vector<std::uint32_t> view;
  };
  // Squares A (view 0), B (view 1), C (view 0, overlapping A: the same view adds no split).
  const auto A = square3(-0.5, -0.5, 0.3, 0.3), B = square3(-0.1, -0.2, 0.7, 0.9), C = square3(0.1, 0.1, 0.4, 0.5);
  fast::PieceShadows sh;
  sh.rings = {A, B, C};
  sh.view = {0, 1, 0};
  std::vector<fast::ShadowFragment> frags;
  REQUIRE(fast::shadow_overlay(P, sh, frags));
  double none = 0, only0 = 0, only1 = 0, both = 0, total = 0;
  for (const auto& f : frags) {
    const double a = 0.5 * ring_area2(f.ring);
    CHECK(a > 0);
    total += a;
    if (f.views.empty()) none += a;
    else if (f.views == std::vector<std::uint32_t>{0}) only0 += a;
    else if (f.views == std::vector<std::uint32_t>{1}) only1 += a;
    else if (f.views == std::vector<std::uint32_t>{0, 1}) both += a;
    else FAIL("unexpected label");
  }
  // view 0 covers A u C: A = 0.64, C \ A = 0.3 * 0.4 - 0.2 * 0.2 = 0.08; view 1 covers B = 0.88.
  // A n B = [-0.1, 0.3] x [-0.2, 0.3] = 0.2; (C \ A) n B = C \ A (C lies in B) = 0.08.
  const double U0 = 0.64 + 0.08, U1 = 0.88, I = 0.2 + 0.08;
  CHECK(total == Approx(4).epsilon(1e-14));
  CHECK(both == Approx(I).epsilon(1e-14));
  CHECK(only0 == Approx(U0 - I).epsilon(1e-14));
  CHECK(only1 == Approx(U1 - I).epsilon(1e-14));
  CHECK(none == Approx(4 - (U0 + U1 - I)).epsilon(1e-14));
  // A shadow reaching outside the piece is clipped to it.
  fast::PieceShadows big;
  big.rings = {square3(0.5, 0.5, 3, 3)};
  big.view = {0};
  REQUIRE(fast::shadow_overlay(P, big, frags));
  double hidden = 0;
  for (const auto& f : frags)
    if (!f.views.empty()) hidden += 0.5 * ring_area2(f.ring);
  CHECK(hidden == Approx(0.25).epsilon(1e-14));
  // Budgets: fewer fragments or splits than needed refuse.
  CHECK_FALSE(fast::shadow_overlay(P, sh, frags, 2));
  CHECK_FALSE(fast::shadow_overlay(P, sh, frags, 2048, 1));
}

TEST_CASE("shadow_overlay: with stop_at_view0, a sliver left between observer shadows is closed", "[fast][shadows]") {
  const ClippedPiece P = square_piece();
  // The observer's shadows cover [-1, 1]^2 but the strip 0 <= x <= gap; an ancestor's square
  // [-1/2, 1/2]^2 crosses the strip.
  auto overlay = [&](double gap, bool stop) {
    fast::PieceShadows sh;
    sh.rings = {square3(-1, -1, 0, 1), square3(gap, -1, 1, 1), square3(-0.5, -0.5, 0.5, 0.5)};
    sh.view = {0, 0, 1};
    std::vector<fast::ShadowFragment> frags;
    bool all_closed = false;
    REQUIRE(fast::shadow_overlay(P, sh, frags, 2048, 65536, stop, 0, &all_closed));
    CHECK(all_closed == (stop && gap < 1e-10));  // every fragment hidden from the observer or a sliver
    double by_ancestor_only = 0, total = 0;
    for (const auto& f : frags) {
      total += 0.5 * ring_area2(f.ring);
      if (f.views == std::vector<std::uint32_t>{1}) by_ancestor_only += 0.5 * ring_area2(f.ring);
    }
    CHECK(total == Approx(4).epsilon(1e-14));
    return std::make_pair(frags.size(), by_ancestor_only);
  };
  // A strip 5e-11 wide is a sliver (thinner than 1e-10 of the piece's extent): it closes, and the
  // overlay ends before the ancestor's square (three fragments, none labelled by the ancestor alone).
  const double thin = 5e-11;
  CHECK(fast::is_sliver({{0, -1}, {thin, -1}, {thin, 1}, {0, 1}}, ring_area2(P.ring), fast::extent(P.ring)));
  const auto closed = overlay(thin, true);
  CHECK(closed.first == 3);
  CHECK(closed.second == 0);
  // Without stop_at_view0 the square splits the strip: its part 1 x thin is the ancestor's alone.
  const auto split = overlay(thin, false);
  CHECK(split.second == Approx(thin).epsilon(1e-6));
  // A strip 1/10 wide is not a sliver: the square splits it either way.
  CHECK_FALSE(fast::is_sliver({{0, -1}, {0.1, -1}, {0.1, 1}, {0, 1}}, ring_area2(P.ring), fast::extent(P.ring)));
  CHECK(overlay(0.1, true).second == Approx(0.1).epsilon(1e-12));
}

TEST_CASE("piece_shadows: the pruned candidates cast the same shadows as every candidate alone", "[fast][shadows]") {
  // Random scenes of small floating triangles over a gridded floor (many candidates per piece,
  // some on grid planes through the pyramid's apex or touching its side planes), from viewpoints
  // near and far, with Embree's box query and with the BVH (also on each piece alone: a block of
  // one piece, traversed by its pyramid): the rings of each piece, bit for bit, with and without
  // ShadowOptions::prune.
  std::size_t rings_total = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    CAPTURE(seed);
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(-4, 4), h(0.05, 3);
    auto grid = [&](double v) { return seed % 3 == 0 ? std::round(4 * v) / 4 : v; };
    std::vector<Triangle> tris = test::rect_z(-4, 4, -4, 4, 0);
    for (int i = -3; i < 3; ++i)
      for (int j = -3; j < 3; ++j) {
        const auto q = test::rect_z(i, i + 1, j, j + 1, 0);
        tris.insert(tris.end(), q.begin(), q.end());
      }
    for (int t = 0; t < 150; ++t) {
      const Vec3 c{grid(u(g)), grid(u(g)), grid(h(g))};
      Triangle T;
      for (auto& p : T) p = {grid(c[0] + 0.3 * u(g) / 4), grid(c[1] + 0.3 * u(g) / 4), grid(std::max(0.0, c[2] + 0.3 * u(g) / 4))};
      tris.push_back(T);
    }
    fast::EmbreeScene rays(tris);
    const fast::TriangleBvh bvh(tris);
    const fast::FastScene s{tris, rays};
    const KernelBox k{{1 + std::fabs(u(g)) / 2, 1 + std::fabs(u(g)) / 2, 0.5}};
    const Vec3 x{u(g) / 2, u(g) / 2, 0};
    const std::vector<Vec3> views{{u(g), u(g), 3.5 + std::fabs(u(g))}, {4 * u(g), 4 * u(g), 0.5 + std::fabs(u(g))}};
    const auto all = fast::box_pieces(s, k, x);
    std::vector<std::vector<ClippedPiece>> sets{all};
    for (const ClippedPiece& p : all) sets.push_back({p});
    for (int with_bvh = 0; with_bvh < 2; ++with_bvh)
      for (std::size_t si = 0; si < sets.size(); ++si) {
        if (!with_bvh && si > 0) break;  // Embree's path has no blocks
        CAPTURE(with_bvh, si);
        const auto& pieces = sets[si];
        fast::ShadowOptions on, off;
        off.prune = false;
        if (with_bvh) on.bvh = off.bvh = &bvh;
        const auto a = fast::piece_shadows(s, pieces, k, x, views, on);
        const auto b = fast::piece_shadows(s, pieces, k, x, views, off);
        REQUIRE(a.size() == b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
          CAPTURE(i);
          CHECK(a[i].whole == b[i].whole);
          CHECK(a[i].view == b[i].view);
          REQUIRE(a[i].rings == b[i].rings);
          rings_total += a[i].rings.size();
        }
      }
  }
  CHECK(rings_total > 100);  // not a comparison of empty shadows
}
