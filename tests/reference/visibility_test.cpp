// Tests of the exact visible domains D(y, x) and V(y, x, a): closed-form occlusion, walls on
// floors, exact consistency relations, and a statistical cross-check against brute force
// (uniform samples on the clipped surfaces with exact point-to-point segment tests).
#include <catch2/catch.hpp>

#include <random>

#include "../test_util.h"
#include "brute_force.h"
#include "vkd/exact_domains.h"

using namespace vkd;
using vkd::test::rational;
using vkd::test::rect_factor_z;
using vkd::test::cat;
using vkd::test::rect_z;
using vkd::test::soup;

namespace {

// F of a rectangle in the plane x = c spanning [y0,y1] x [z0,z1]: rect_factor_z with axes relabelled.
mpq_class rect_factor_x(const Vec3& x, const Vec3& h, double y0, double y1, double z0, double z1, double c) {
  return rect_factor_z({x[1], x[2], x[0]}, {h[1], h[2], h[0]}, y0, y1, z0, z1, c);
}

std::vector<Triangle> rect_x(double y0, double y1, double z0, double z1, double c) {
  return {{{{c, y0, z0}, {c, y1, z0}, {c, y1, z1}}}, {{{c, y0, z0}, {c, y1, z1}, {c, y0, z1}}}};
}

}  // namespace

TEST_CASE("square occluder halfway: floor minus a square twice its size", "[visibility][analytic]") {
  const Vec3 x{0, 0, 0}, h{0.5, 0.5, 0.5}, y{0, 0, 3};
  const auto floor = rect_z(-4, 4, -4, 4, 0);
  const mpq_class full = rect_factor_z(x, h, -4, 4, -4, 4, 0);

  SECTION("centred: shadow inside the box") {
    Scene s = soup(cat(floor, rect_z(-0.125, 0.125, -0.125, 0.125, 1.5)));
    ExactReference ref(s);
    auto r = ref.query({h}, x, y, {y}, {});
    mpq_class obs = full - rect_factor_z(x, h, -0.25, 0.25, -0.25, 0.25, 0);
    REQUIRE(r.full.factor == rational(full));
    REQUIRE(r.observer->factor == rational(obs));
    REQUIRE(r.observer->area == rational(mpq_class(1) - mpq_class(1, 4)));
    REQUIRE(r.ancestors[0].factor == r.observer->factor);
  }
  SECTION("shadow partly outside the box") {
    Scene s = soup(cat(floor, rect_z(0.075, 0.325, -0.125, 0.125, 1.5)));  // shadow x in [0.15, 0.65]
    ExactReference ref(s);
    auto r = ref.query({h}, x, y, {}, {});
    mpq_class obs = full - rect_factor_z(x, h, 0.15, 0.5, -0.25, 0.25, 0);
    // 0.075 and 0.325 are not dyadic: the shadow is twice their exact double values
    mpq_class want = full - rect_factor_z(x, h, 2 * 0.075, 0.5, -0.25, 0.25, 0);
    CAPTURE(r.observer->factor.to_decimal(25));
    REQUIRE(r.observer->factor == rational(want));
    REQUIRE(std::fabs(r.observer->factor.to_double() - obs.get_d()) < 1e-15);
    mpq_class area = 1 - (mpq_class(0.5) - 2 * mpq_class(0.075)) * mpq_class(1, 2);
    REQUIRE(r.observer->area == rational(area));
  }
  SECTION("two overlapping occluders at different heights") {
    // A at z = 1.5 (scale 2): shadow [-0.25,0.25]^2; B at z = 2 (scale 3): shadow [0,0.375] x [-0.09375,0.28125].
    auto occ = cat(rect_z(-0.125, 0.125, -0.125, 0.125, 1.5), rect_z(0, 0.125, -0.03125, 0.09375, 2));
    Scene s = soup(cat(floor, occ));
    ExactReference ref(s);
    auto r = ref.query({h}, x, y, {}, {});
    mpq_class A = rect_factor_z(x, h, -0.25, 0.25, -0.25, 0.25, 0);
    mpq_class B = rect_factor_z(x, h, 0, 0.375, -0.09375, 0.28125, 0);
    mpq_class AB = rect_factor_z(x, h, 0, 0.25, -0.09375, 0.25, 0);
    REQUIRE(r.observer->factor == rational(full - A - B + AB));
  }
}

TEST_CASE("a wall standing on a floor hides the floor behind it, with no leak at its foot", "[visibility][analytic]") {
  const Vec3 x{0, 0, 0}, h{0.5, 0.5, 0.5};
  const Vec3 y{-2, 0.3, 0.5}, a_behind{2, 0, 0.5};
  // floor z = 0, wall in the plane x = 0.125 from z = 0 to z = 1
  Scene s = soup(cat(rect_z(-4, 4, -4, 4, 0), rect_x(-4, 4, 0, 1, 0.125)));
  ExactReference ref(s);
  auto r = ref.query({h}, x, y, {a_behind, y}, {});
  const mpq_class floor_front = rect_factor_z(x, h, -0.5, 0.125, -0.5, 0.5, 0);
  const mpq_class floor_back = rect_factor_z(x, h, 0.125, 0.5, -0.5, 0.5, 0);
  const mpq_class wall = rect_factor_x(x, h, -0.5, 0.5, 0, 0.5, 0.125);
  REQUIRE(r.full.factor == rational(floor_front + floor_back + wall));
  REQUIRE(r.observer->factor == rational(floor_front + wall));
  REQUIRE(r.observer->area == rational(mpq_class(0.625) + mpq_class(0.5)));
  // The ancestor behind the wall sees the back floor and the wall (two-sided): V is the wall.
  REQUIRE(r.ancestors[0].factor == rational(wall));
  REQUIRE(r.ancestors[1].factor == r.observer->factor);
  // point-to-point: a floor point just behind the wall's foot is hidden, one just before it seen
  REQUIRE_FALSE(ref.visible(y, {0.125 + 1.0 / 1024, 0, 0}));
  REQUIRE(ref.visible(y, {0.125 - 1.0 / 1024, 0, 0}));
  // the foot itself lies on the wall's plane: the wall does not block it
  REQUIRE(ref.visible(y, {0.125, 0, 0}));
}

TEST_CASE("an observer in a receiver plane sees it edge-on while a grazing observer sees it all", "[visibility]") {
  const Vec3 x{0, 0, 0}, h{0.5, 0.5, 0.5};
  Scene s = soup(rect_z(-4, 4, -4, 4, 0));
  ExactReference ref(s);
  auto r = ref.query({h}, x, Vec3{0, -10, 0}, {}, {});
  REQUIRE(r.observer->factor.is_zero());
  REQUIRE(r.observer->area.is_zero());
  auto g = ref.query({h}, x, Vec3{0, -10, 1e-9}, {}, {});
  REQUIRE(g.observer->factor == r.full.factor);
}

TEST_CASE("exact consistency on random scenes", "[visibility][consistency]") {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  const KernelBox k{{0.5, 0.5, 0.5}};
  for (int it = 0; it < 12; ++it) {
    std::vector<Triangle> tris = rect_z(-3, 3, -3, 3, 0);
    for (int t = 0; t < 10; ++t) {
      Vec3 c{U(rng) * 0.8, U(rng) * 0.8, 0.3 + 1.2 * (U(rng) + 1)};
      tris.push_back({c + Vec3{U(rng) * 0.4, U(rng) * 0.4, U(rng) * 0.4}, c + Vec3{U(rng) * 0.4, U(rng) * 0.4, U(rng) * 0.4},
                      c + Vec3{U(rng) * 0.4, U(rng) * 0.4, U(rng) * 0.4}});
    }
    Scene s = soup(tris);
    ExactReference ref(s);
    const Vec3 y{U(rng), U(rng), 4};
    const Vec3 a1{U(rng) * 2, U(rng) * 2, 3.5};
    auto r = ref.query(k, {0, 0, 0}, y, {a1, y}, {});
    CAPTURE(it);
    REQUIRE(r.observer->factor.termwise_le(r.full.factor));
    REQUIRE(r.observer->area.termwise_le(r.full.area));
    REQUIRE(r.ancestors[0].factor.termwise_le(r.observer->factor));
    REQUIRE(r.ancestors[1].factor == r.observer->factor);
    REQUIRE(r.ancestors[1].area == r.observer->area);
  }
  // nothing between y and B(x): observer == full
  std::vector<Triangle> tris = cat(rect_z(-3, 3, -3, 3, 0), rect_z(2, 3, 2, 3, 1));
  Scene s = soup(tris);
  ExactReference ref(s);
  auto r = ref.query(k, {0, 0, 0}, Vec3{0, 0, 2}, {}, {});
  REQUIRE(r.observer->factor == r.full.factor);
  REQUIRE(r.observer->area == r.full.area);
}

TEST_CASE("statistical cross-check against brute force on a random scene", "[visibility][statistical]") {
  std::mt19937_64 rng(1234);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Triangle> tris = rect_z(-3, 3, -3, 3, 0);
  // a wall through the box and random occluders above it
  auto wall = rect_x(-3, 3, -0.2, 0.4, 0.1);
  tris.insert(tris.end(), wall.begin(), wall.end());
  for (int t = 0; t < 12; ++t) {
    Vec3 c{U(rng) * 0.6, U(rng) * 0.6, 0.2 + (U(rng) + 1)};
    tris.push_back({c + Vec3{U(rng) * 0.3, U(rng) * 0.3, U(rng) * 0.3}, c + Vec3{U(rng) * 0.3, U(rng) * 0.3, U(rng) * 0.3},
                    c + Vec3{U(rng) * 0.3, U(rng) * 0.3, U(rng) * 0.3}});
  }
  Scene s = soup(tris);
  ExactReference ref(s);
  const KernelBox k{{0.5, 0.5, 0.5}};
  const Vec3 x{0, 0, 0}, y{-1.5, 0.4, 2.5}, a{1.2, -0.7, 1.8};
  auto r = ref.query(k, x, y, {a}, {});
  REQUIRE(r.observer->factor.to_double() < r.full.factor.to_double() * 0.95);  // occlusion present
  REQUIRE(r.ancestors[0].factor.to_double() < r.observer->factor.to_double());
  auto bf = vkd::test::brute_force(ref, k, x, y, {a}, 20000, 1234);
  CAPTURE(bf.observer, bf.observer_se, r.observer->factor.to_double());
  REQUIRE(std::fabs(vkd::test::zscore(bf.observer, bf.observer_se, r.observer->factor.to_double())) < 4);
  CAPTURE(bf.ancestors[0], bf.ancestors_se[0], r.ancestors[0].factor.to_double());
  REQUIRE(std::fabs(vkd::test::zscore(bf.ancestors[0], bf.ancestors_se[0], r.ancestors[0].factor.to_double())) < 4);
}

// Occluders that rise above the viewpoints' levels (over the floor, the receiver): part of each
// does not project forward from the viewpoint, and the engine takes what it hides as the cover
// clipped by four half-planes (receiver_shadows.cpp) instead of a projection. Checked against
// brute force (exact point-to-point segment tests on uniform samples) on three random scenes:
// 6 z-tests (observer and ancestor), Sidak at family-wise alpha = 1e-4: 1.67e-5 each, |z| < 4.31.
TEST_CASE("occluders that rise above the viewpoints: statistical cross-check against brute force",
          "[visibility][statistical]") {
  const KernelBox k{{0.5, 0.5, 0.5}};
  const Vec3 x{0, 0, 0};
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(-1, 1), Z(0.8, 2.0);
    std::vector<Triangle> tris = rect_z(-3, 3, -3, 3, 0);
    for (int t = 0; t < 4; ++t) {  // between the box and the observer (x < 0) or the ancestor (x > 0)
      const double xw = (t % 2 ? 0.55 : -0.55) + 0.1 * U(rng), y0 = 0.7 * U(rng) - 0.3, y1 = y0 + 0.2 + 0.1 * (U(rng) + 1);
      // a slanted quad (two triangles), its foot near the floor, its top above both viewpoints
      // (z 0.6 and 0.5)
      const Vec3 p0{xw + 0.1 * U(rng), y0, 0.05 * (U(rng) + 1)}, p1{xw + 0.1 * U(rng), y1, 0.05 * (U(rng) + 1)};
      const Vec3 p2{xw + 0.3 * U(rng), y1, Z(rng)}, p3{xw + 0.3 * U(rng), y0, Z(rng)};
      tris.push_back({p0, p1, p2});
      tris.push_back({p0, p2, p3});
    }
    Scene s = soup(tris);
    ExactReference ref(s);
    const Vec3 y{-1.0 + 0.1 * U(rng), 0.3 * U(rng), 0.6}, a{1.0 + 0.1 * U(rng), 0.3 * U(rng), 0.5};
    auto r = ref.query(k, x, y, {a}, {});
    CAPTURE(seed, r.full.factor.to_double(), r.observer->factor.to_double(), r.ancestors[0].factor.to_double());
    REQUIRE(r.observer->factor.to_double() < r.full.factor.to_double() * 0.9);  // occlusion present
    REQUIRE(r.ancestors[0].factor.to_double() < r.observer->factor.to_double());
    auto bf = vkd::test::brute_force(ref, k, x, y, {a}, 20000, seed);
    CAPTURE(bf.observer, bf.observer_se, bf.ancestors[0], bf.ancestors_se[0]);
    REQUIRE(std::fabs(vkd::test::zscore(bf.observer, bf.observer_se, r.observer->factor.to_double())) < 4.31);
    REQUIRE(std::fabs(vkd::test::zscore(bf.ancestors[0], bf.ancestors_se[0], r.ancestors[0].factor.to_double())) < 4.31);
  }
}
