// cover_guess: the exact engine's double guide, on hand-made receivers: two adjacent occluders
// that cover a receiver only together are both proposed (and a far one is not), one that covers
// it alone is proposed alone, a partial cover and a viewpoint in the receiver's plane give nothing.
#include <catch2/catch.hpp>

#include "vkd/cover_guess.h"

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
