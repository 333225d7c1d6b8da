// cover_guess: the exact engine's double guide, on hand-made receivers: two adjacent occluders
// that cover a receiver only together are both proposed (and a far one is not), one that covers
// it alone is proposed alone, a partial cover and a viewpoint in the receiver's plane give nothing;
// sees_some_point against hand-made occluders and against exact point-to-point visibility.
#include <catch2/catch.hpp>

#include <random>

#include "vkd/cover_guess.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

// The triangle (0,0,0), (1,0,0), (0,1,0) as a receiver (frame: projection on x, y).
GuideReceiver floor_receiver() {
  GuideReceiver r;
  r.triangle = 0;
  r.N = {0, 0, 1};
  r.A = {0, 0, 0};
  r.i = 0, r.j = 1;
  r.ring3 = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  r.ring = {{0, 0}, {1, 0}, {0, 1}};
  return r;
}

}  // namespace

TEST_CASE("cover_guess proposes the occluders that cover a receiver together", "[reference][guide]") {
  const GuideReceiver r = floor_receiver();
  const Vec3 v{0.25, 0.25, 4};
  // tris[0] is the receiver; 1 and 2 split the square [-1, 2]^2 at z = 1 along the diagonal from
  // (-1, -1) to (2, 2), which crosses the receiver: neither covers it alone. 3 is far away.
  const std::vector<Triangle> tris{{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                   {{{-1, -1, 1}, {2, -1, 1}, {2, 2, 1}}},
                                   {{{-1, -1, 1}, {2, 2, 1}, {-1, 2, 1}}},
                                   {{{10, 10, 1}, {11, 10, 1}, {10, 11, 1}}}};
  const auto few = cover_guess(r, v, tris, {0, 1, 2, 3});
  REQUIRE(few);
  CHECK(*few == std::vector<std::size_t>{1, 2});
}

TEST_CASE("cover_guess proposes one occluder that holds the receiver alone", "[reference][guide]") {
  const GuideReceiver r = floor_receiver();
  const std::vector<Triangle> tris{{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                   {{{-0.2, -0.2, 1}, {0.3, -0.2, 1}, {-0.2, 0.3, 1}}},   // small: part of it
                                   {{{-3, -3, 2}, {6, -3, 2}, {-3, 6, 2}}}};              // all of it
  const auto few = cover_guess(r, Vec3{0.3, 0.3, 5}, tris, {1, 2});
  REQUIRE(few);
  CHECK(*few == std::vector<std::size_t>{2});
}

TEST_CASE("cover_guess gives nothing for a partial cover or an edge-on view", "[reference][guide]") {
  const GuideReceiver r = floor_receiver();
  const std::vector<Triangle> tris{{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                   {{{-0.2, -0.2, 1}, {0.3, -0.2, 1}, {-0.2, 0.3, 1}}}};
  CHECK_FALSE(cover_guess(r, Vec3{0.3, 0.3, 5}, tris, {1}));
  CHECK_FALSE(cover_guess(r, Vec3{3, 3, 0}, tris, {1}));  // v in the receiver's plane
}

TEST_CASE("sees_some_point: a segment past every candidate, with a margin", "[reference][guide]") {
  const GuideReceiver r = floor_receiver();
  const Vec3 v{1.0 / 3, 1.0 / 3, 4};  // above the centroid
  const Triangle floor{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  CHECK(sees_some_point(r, v, {floor}, {0}));  // nothing but the receiver itself
  // One occluder over the whole receiver hides every point.
  CHECK_FALSE(sees_some_point(r, v, {floor, {{{-3, -3, 2}, {6, -3, 2}, {-3, 6, 2}}}}, {0, 1}));
  CHECK_FALSE(sees_some_point(r, v, {floor, {{{-3, -3, 1}, {6, -3, 1}, {-3, 6, 1}}}}, {0, 1}));  // near the receiver
  CHECK_FALSE(sees_some_point(r, v, {floor, {{{-3, -3, 3.9}, {6, -3, 3.9}, {-3, 6, 3.9}}}}, {0, 1}));  // near v
  // A small one over the centroid alone: a point halfway to a vertex is seen past it.
  const Triangle small{{{0.3, 0.3, 2}, {0.37, 0.3, 2}, {0.3, 0.37, 2}}};
  CHECK(sees_some_point(r, v, {floor, small}, {0, 1}));
  // Small ones over the centroid and over each halfway point: nothing is claimed, though most of
  // the receiver is visible (false says nothing).
  std::vector<Triangle> tris{floor, small};
  for (const Vec3& q : r.ring3) {
    const Vec3 m = 0.5 * (Vec3{1.0 / 3, 1.0 / 3, 0} + q), at = v + 0.5 * (m - v);  // halfway up the segment
    tris.push_back({{{at[0] - 0.02, at[1] - 0.02, at[2]}, {at[0] + 0.03, at[1] - 0.02, at[2]}, {at[0] - 0.02, at[1] + 0.03, at[2]}}});
  }
  CHECK_FALSE(sees_some_point(r, v, tris, {0, 1, 2, 3, 4}));
  CHECK(sees_some_point(r, v, tris, {0, 2, 3, 4}));  // the centroid's occluder left out: seen
}

TEST_CASE("sees_some_point: whenever it says so, some probed point is exactly visible", "[reference][guide]") {
  // Random occluders above the floor triangle (z = 0, so its probed points, averages of its double
  // vertices, lie exactly on it); exact point-to-point visibility as the independent check.
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> U(-0.5, 1.5), Z(0.1, 3);
  const GuideReceiver r = floor_receiver();
  int claimed = 0, trials = 0;
  for (int t = 0; t < 300; ++t) {
    Scene s;
    s.triangles.push_back({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}});
    const int n = 1 + int(g() % 6);
    for (int k = 0; k < n; ++k) {
      const double z = Z(g);
      const Vec3 c{U(g), U(g), z};
      s.triangles.push_back({c, c + Vec3{0.5 * U(g), 0.5 * U(g), 0.2 * U(g)}, c + Vec3{0.5 * U(g), 0.5 * U(g), 0.2 * U(g)}});
    }
    const Vec3 v{U(g), U(g), 3.5};
    std::vector<std::size_t> all;
    for (std::size_t k = 0; k < s.triangles.size(); ++k) all.push_back(k);
    ++trials;
    if (!sees_some_point(r, v, s.triangles, all)) continue;
    ++claimed;
    ExactReference ref(s);
    Vec3 c{0, 0, 0};
    for (const Vec3& q : r.ring3) c = c + (1.0 / 3) * q;  // as sees_some_point averages
    std::vector<Vec3> probes{c};
    for (const Vec3& q : r.ring3) probes.push_back(0.5 * (c + q));
    bool any = false;
    for (const Vec3& p : probes) any = any || ref.visible(v, p, {0});
    CAPTURE(t, v[0], v[1]);
    CHECK(any);
  }
  CHECK(claimed > 50);
  CHECK(claimed < trials);  // and it does say nothing at times
}
