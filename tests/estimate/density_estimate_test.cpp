// Density estimation stage by stage, against values worked out here from the definitions
// (closed-form factors of rectangles, exact kernel weights), and consistency relations.
#include "estimate/density_estimate.h"

#include <catch2/catch.hpp>

#include <random>
#include <tuple>

#include "../test_util.h"

using namespace vkd;
using vkd::test::rect_factor_z;
using vkd::test::cat;
using vkd::test::rect_z;

namespace {

// Exact K(H^-1 (p - x)) P.
mpq_class weight(const Vec3& p, const Vec3& x, const Vec3& h, double power) {
  mpq_class K(27, 64);
  for (int m = 0; m < 3; ++m) {
    mpq_class u = (mpq_class(p[m]) - mpq_class(x[m])) / mpq_class(h[m]);
    if (u < -1 || u > 1) return 0;
    K *= 1 - u * u;
  }
  return K * mpq_class(power);
}

Photon photon(const ExactReference& ref, Vec3 p, Vec3 a, double power) {
  auto on = ref.triangles_containing(p);
  REQUIRE(!on.empty());
  return {p, a, power, on.front()};
}

double rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

}  // namespace

TEST_CASE("estimate: a wall on a floor, every stage by hand", "[estimate]") {
  const Vec3 x{0, 0, 0}, h{0.5, 0.5, 0.5}, y{-2, 0.3, 0.5};
  std::vector<Triangle> wall = {{{{0.125, -4, 0}, {0.125, 4, 0}, {0.125, 4, 1}}}, {{{0.125, -4, 0}, {0.125, 4, 1}, {0.125, -4, 1}}}};
  Scene s;
  s.triangles = cat(rect_z(-4, 4, -4, 4, 0), wall);
  ExactReference ref(s);
  const Vec3 a_front{-1, 0, 1}, a_back{1, 0, 0.5}, a_high{-0.5, 0.5, 2};
  std::vector<Photon> ph = {
      photon(ref, {-0.25, 0, 0}, a_front, 1),        // seen by y, its ancestor sees x
      photon(ref, {0.25, 0.1, 0}, a_front, 2),       // behind the wall: not seen by y
      photon(ref, {-0.1, 0.2, 0}, a_back, 3),        // seen by y; ancestor behind the wall: VA drops it
      photon(ref, {0.125, 0.1, 0.25}, a_front, 1.5), // on the wall's front, seen by y
      photon(ref, {0.6, 0, 0}, a_front, 9),          // outside the box
      photon(ref, {-0.3, -0.2, 0}, a_high, 0.5),     // seen by y, ancestor sees x
  };
  PhotonMap map(ph);
  ExactNormalizer norm(ref);
  DensityEstimator est(ref, norm, {h}, y, map);
  PointEstimate pe = est.estimate(x, parse_stages("none,VO,VONO,VONOVA,VONOVANA"));

  auto W = [&](std::size_t i) { return weight(ph[i].p, x, h, ph[i].power); };
  const mpq_class F_t = rect_factor_z(x, h, -4, 4, -4, 4, 0);  // tangent plane z = 0 in the box
  const mpq_class floor_front = rect_factor_z(x, h, -0.5, 0.125, -0.5, 0.5, 0);
  const mpq_class wall_f = rect_factor_z({x[1], x[2], x[0]}, {h[1], h[2], h[0]}, -0.5, 0.5, 0, 0.5, 0.125);
  const mpq_class F_D = floor_front + wall_f;
  const double E_none = mpq_class((W(0) + W(1) + W(2) + W(3) + W(5)) / F_t).get_d();
  const double E_vo = mpq_class((W(0) + W(2) + W(3) + W(5)) / F_t).get_d();
  const double E_vono = mpq_class((W(0) + W(2) + W(3) + W(5)) / F_D).get_d();
  const double E_vonova = mpq_class((W(0) + W(3) + W(5)) / F_D).get_d();
  REQUIRE(rel(pe.F_t, F_t.get_d()) < 1e-15);
  REQUIRE(rel(pe.F_observer, F_D.get_d()) < 1e-15);
  REQUIRE(rel(pe.stages[0]->E, E_none) < 1e-14);
  REQUIRE(pe.stages[0]->photons_used == 5);
  REQUIRE(rel(pe.stages[1]->E, E_vo) < 1e-14);
  REQUIRE(pe.stages[1]->photons_used == 4);
  REQUIRE(rel(pe.stages[2]->E, E_vono) < 1e-14);
  REQUIRE(rel(pe.stages[3]->E, E_vonova) < 1e-14);
  REQUIRE(pe.stages[3]->photons_used == 3);
  // Both remaining ancestors see all of D(y, x): VONOVANA equals VONOVA.
  REQUIRE(pe.stages[4]->distinct_ancestors == 2);
  REQUIRE(rel(pe.stages[4]->E, E_vonova) < 1e-14);
}

TEST_CASE("estimate: per-ancestor normalization with partial ancestor views, by hand", "[estimate]") {
  // Floor z = 0, a square occluder [-1/8, 1/8]^2 at z = 3/2, observer straight above at z = 3.
  const Vec3 x{0, 0, 0}, h{0.5, 0.5, 0.5}, y{0, 0, 3};
  Scene s;
  s.triangles = cat(rect_z(-4, 4, -4, 4, 0), rect_z(-0.125, 0.125, -0.125, 0.125, 1.5));
  ExactReference ref(s);
  const Vec3 a1{0.5, 0, 3}, a2{-0.5, 0, 3}, a_blocked{0, 0.0625, 3};
  std::vector<Photon> ph = {
      photon(ref, {0.375, 0.375, 0}, a1, 1),    photon(ref, {-0.375, 0.125, 0}, a1, 2),
      photon(ref, {0.3125, -0.3125, 0}, a2, 4), photon(ref, {0.125, 0.125, 0}, a1, 8),  // in y's shadow
      photon(ref, {-0.4375, 0, 0}, a_blocked, 16),                                      // a does not see x
  };
  PhotonMap map(ph);
  ExactNormalizer norm(ref);
  DensityEstimator est(ref, norm, {h}, y, map);
  PointEstimate pe = est.estimate(x, parse_stages("VONOVA,VONOVANA,none"));
  auto W = [&](std::size_t i) { return weight(ph[i].p, x, h, ph[i].power); };
  const mpq_class full = rect_factor_z(x, h, -4, 4, -4, 4, 0);
  const mpq_class F_D = full - rect_factor_z(x, h, -0.25, 0.25, -0.25, 0.25, 0);
  // a1 = (1/2, 0, 3): the occluder's shadow from a1 on the floor is [-3/4,-1/4] x [-1/4,1/4]
  const mpq_class F_V1 = full - rect_factor_z(x, h, -0.5, 0.25, -0.25, 0.25, 0);
  const mpq_class F_V2 = full - rect_factor_z(x, h, -0.25, 0.5, -0.25, 0.25, 0);
  const double E_vonova = mpq_class((W(0) + W(1) + W(2)) / F_D).get_d();
  const double E_na = mpq_class((W(0) + W(1)) / F_V1 + W(2) / F_V2).get_d();
  const double E_none = mpq_class((W(0) + W(1) + W(2) + W(3) + W(4)) / full).get_d();
  REQUIRE(!pe.stages[1]);
  REQUIRE(rel(pe.stages[0]->E, E_none) < 1e-14);
  REQUIRE(rel(pe.stages[3]->E, E_vonova) < 1e-14);
  REQUIRE(pe.stages[3]->photons_used == 3);
  REQUIRE(rel(pe.stages[4]->E, E_na) < 1e-14);
  REQUIRE(pe.stages[4]->distinct_ancestors == 2);
  REQUIRE(pe.stages[4]->E > pe.stages[3]->E);  // smaller domains, larger estimate
}

TEST_CASE("estimate: an ancestor in x's plane, seen (contract) and blind, by hand", "[estimate][coplanar]") {
  // A concave corner: floor z = 0 (x >= 0) and a wall x = 0; x on the floor beside the wall.
  const Vec3 x{0.125, 0, 0}, h{0.25, 0.25, 0.25}, y{1, 0, 1};
  Scene s;
  s.triangles = cat(rect_z(0, 2, -1, 1, 0), {{{{0, -1, 0}, {0, 1, 0}, {0, 1, 2}}}, {{{0, -1, 0}, {0, 1, 2}, {0, -1, 2}}}});
  ExactReference ref(s);
  const Vec3 a_floor{0.5, 0, 0}, a_high{0.5, 0, 1};
  std::vector<Photon> ph = {
      photon(ref, {0, 0, 0.125}, a_floor, 1),    // on the wall, from an ancestor in the floor's plane
      photon(ref, {0.125, 0.0625, 0}, a_high, 2),  // on the floor, from above
  };
  PhotonMap map(ph);
  ExactNormalizer norm(ref);
  auto W = [&](std::size_t i) { return weight(ph[i].p, x, h, ph[i].power); };
  const mpq_class floor_f = rect_factor_z(x, h, 0, 0.375, -0.25, 0.25, 0);
  const mpq_class wall_f = rect_factor_z({x[1], x[2], x[0]}, {h[1], h[2], h[0]}, -0.25, 0.25, 0, 0.25, 0);
  // Closed forms: (27/64) h^2 (9/8)(4/3) and (27/64) h^2 (3/4)(4/3)(2/3).
  REQUIRE(floor_f == mpq_class(27, 64) * mpq_class(1, 16) * mpq_class(3, 2));
  REQUIRE(wall_f == mpq_class(27, 64) * mpq_class(1, 16) * mpq_class(2, 3));
  const mpq_class F_D = floor_f + wall_f;  // y sees both; so does a_high; a_floor sees the wall only
  for (CoplanarAncestors mode : {CoplanarAncestors::See, CoplanarAncestors::Blind}) {
    CAPTURE(coplanar_ancestors_name(mode));
    DensityEstimator est(ref, norm, {h}, y, map, mode);
    PointEstimate pe = est.estimate(x, parse_stages("VONO,VONOVA,VONOVANA"));
    REQUIRE(rel(pe.F_observer, F_D.get_d()) < 1e-15);
    REQUIRE(rel(pe.stages[2]->E, mpq_class((W(0) + W(1)) / F_D).get_d()) < 1e-14);
    if (mode == CoplanarAncestors::See) {
      // The point-to-point contract: the segment from a_floor to x lies in the floor, nothing blocks it.
      REQUIRE(pe.stages[3]->photons_used == 2);
      REQUIRE(rel(pe.stages[3]->E, mpq_class((W(0) + W(1)) / F_D).get_d()) < 1e-14);
      REQUIRE(rel(pe.stages[4]->E, mpq_class(W(0) / wall_f + W(1) / F_D).get_d()) < 1e-14);
      REQUIRE(pe.stages[4]->distinct_ancestors == 2);
    } else {
      REQUIRE(pe.stages[3]->photons_used == 1);
      REQUIRE(rel(pe.stages[3]->E, mpq_class(W(1) / F_D).get_d()) < 1e-14);
      REQUIRE(rel(pe.stages[4]->E, mpq_class(W(1) / F_D).get_d()) < 1e-14);
      REQUIRE(pe.stages[4]->distinct_ancestors == 1);
    }
  }
  REQUIRE(std::string(coplanar_ancestors_name(CoplanarAncestors::Blind)) == "blind");
  REQUIRE(std::string(coplanar_ancestors_name(CoplanarAncestors::See)) == "see");
}

TEST_CASE("estimate: blind also covers an ancestor a hair off x's plane on a coplanar triangle", "[estimate][coplanar]") {
  // A tilted plane z = x / 2 of two exactly coplanar triangles; the ancestor is a double 1e-9
  // above the plane on the second triangle (as vkd render settles hit points on tilted planes).
  Scene s;
  s.triangles = {{{{0, 0, 0}, {1, 0, 0.5}, {1, 1, 0.5}}}, {{{0, 0, 0}, {1, 1, 0.5}, {0, 1, 0}}}};
  ExactReference ref(s);
  const Vec3 x{0.5, 0.25, 0.25}, a{0.25, 0.75, 0.125 + 1e-9}, y{0.5, 0.25, 2};
  REQUIRE(!ref.in_plane_of(0, a));
  REQUIRE(ref.coplanar(1, 0));
  Photon known = photon(ref, {0.625, 0.25, 0.3125}, a, 1);
  known.ancestor_tri = 1;
  Photon unknown = known;
  unknown.ancestor_tri = kNoTriangle;
  ExactNormalizer norm(ref);
  for (const auto& [ph, mode, used] : {std::tuple{known, CoplanarAncestors::Blind, 0}, {unknown, CoplanarAncestors::Blind, 1},
                                       {known, CoplanarAncestors::See, 1}}) {
    CAPTURE(ph.ancestor_tri, coplanar_ancestors_name(mode));
    PhotonMap map({ph});
    DensityEstimator est(ref, norm, {{0.25, 0.25, 0.25}}, y, map, mode);
    REQUIRE(est.estimate(x, parse_stages("VONOVA")).stages[3]->photons_used == std::size_t(used));
  }
}

TEST_CASE("estimate: with no occluder every visibility stage agrees", "[estimate][consistency]") {
  Scene s;
  s.triangles = rect_z(-4, 4, -4, 4, 0);
  ExactReference ref(s);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-0.6, 0.6), P(0.1, 2);
  std::vector<Photon> ph;
  for (int i = 0; i < 300; ++i) ph.push_back(photon(ref, {U(rng), U(rng), 0}, {U(rng), U(rng), 1 + P(rng)}, P(rng)));
  PhotonMap map(ph);
  ExactNormalizer norm(ref);
  DensityEstimator est(ref, norm, {{0.5, 0.4, 0.3}}, Vec3{0.2, 0.1, 2}, map);
  PointEstimate pe = est.estimate({0.05, -0.1, 0}, parse_stages("none,VO,VONO,VONOVA,VONOVANA"));
  const double E = pe.stages[0]->E;
  REQUIRE(E > 0);
  for (int s2 = 1; s2 < 5; ++s2) {
    CAPTURE(s2, pe.stages[std::size_t(s2)]->E, E);
    REQUIRE(rel(pe.stages[std::size_t(s2)]->E, E) < 1e-13);
    REQUIRE(pe.stages[std::size_t(s2)]->photons_used == pe.stages[0]->photons_used);
  }
}

TEST_CASE("estimate: photons of zero weight (on the box's boundary, or of zero power) are not used", "[estimate]") {
  // Floor z = 0, x = 0, h = 1/2: photons at |u| = 1 on a box face have K = 0.
  Scene s;
  s.triangles = rect_z(-4, 4, -4, 4, 0);
  ExactReference ref(s);
  const Vec3 a{0, 0, 1};
  std::vector<Photon> ph = {
      photon(ref, {0.1, 0.1, 0}, a, 1),    // inside
      photon(ref, {0.5, 0.2, 0}, a, 2),    // on the face x = 1/2: K = 0
      photon(ref, {-0.5, -0.5, 0}, a, 3),  // on an edge of the box: K = 0
      photon(ref, {0.2, -0.3, 0}, a, 0),   // zero power
      photon(ref, {-0.2, 0.3, 0}, a, 4),   // inside
  };
  PhotonMap map(ph);
  ExactNormalizer norm(ref);
  DensityEstimator est(ref, norm, {{0.5, 0.5, 0.5}}, Vec3{0, 0, 2}, map);
  PointEstimate pe = est.estimate({0, 0, 0}, parse_stages("none,VO,VONO,VONOVA,VONOVANA"));
  const mpq_class S = weight(ph[0].p, {0, 0, 0}, {0.5, 0.5, 0.5}, 1) + weight(ph[4].p, {0, 0, 0}, {0.5, 0.5, 0.5}, 4);
  for (int st = 0; st < 5; ++st) {
    CAPTURE(st);
    CHECK(pe.stages[std::size_t(st)]->photons_used == 2);
    CHECK(rel(pe.stages[std::size_t(st)]->E, S.get_d() / pe.F_t) < 1e-14);
  }
  CHECK(pe.stages[4]->distinct_ancestors == 1);
}

TEST_CASE("estimate: x on no triangle, and stages without an observer, are input errors", "[estimate]") {
  Scene s;
  s.triangles = rect_z(-1, 1, -1, 1, 0);
  ExactReference ref(s);
  PhotonMap map({});
  ExactNormalizer norm(ref);
  DensityEstimator est(ref, norm, {{0.5, 0.5, 0.5}}, std::nullopt, map);
  REQUIRE_THROWS_AS(est.estimate({0, 0, 0.1}, parse_stages("none")), InputError);
  REQUIRE_THROWS_AS(est.estimate({0, 0, 0}, parse_stages("VO")), InputError);
  REQUIRE(est.estimate({0, 0, 0}, parse_stages("none")).stages[0]->E == 0);
  REQUIRE_THROWS_AS(parse_stages("VX"), InputError);
}

TEST_CASE("photon map box queries match a linear scan", "[photon_map]") {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Photon> ph;
  for (int i = 0; i < 5000; ++i) ph.push_back({{U(rng), U(rng), U(rng)}, {0, 0, 0}, 1, 0});
  PhotonMap map(ph);
  for (int q = 0; q < 50; ++q) {
    Vec3 c{U(rng), U(rng), U(rng)}, lo, hi;
    for (int m = 0; m < 3; ++m) {
      lo[m] = c[m] - 0.2;
      hi[m] = c[m] + 0.3;
    }
    std::vector<std::size_t> want;
    for (std::size_t i = 0; i < ph.size(); ++i) {
      const Vec3& p = ph[i].p;
      if (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] && p[2] <= hi[2]) want.push_back(i);
    }
    REQUIRE(map.in_box(lo, hi) == want);
  }
}
