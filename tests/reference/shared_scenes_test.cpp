// The shared scenes (../shared/scenes): the public Cornell box (non-planar quads, duplicated
// faces) and Crytek Sponza (262,205 triangles). Run as their own ctest entries, reported as
// skipped (exit 77 from the wrapper) when the scenes are absent. The exact factors are checked
// for their exact invariants and against brute-force estimates with exact segment tests; the
// family of z-tests uses a Sidak-corrected 4-sigma-like bound.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "brute_force.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {
std::string shared_scene(const char* name) {
  const char* env = std::getenv("VKD_SHARED_DIR");
  return std::string(env ? env : VKD_SHARED_DIR) + "/scenes/" + name;
}
}  // namespace

TEST_CASE("Cornell box: exact domains against brute force", "[shared][cornell]") {
  Scene s = load_mesh(shared_scene("CornellBox-Original.obj"));
  REQUIRE(s.triangles.size() == 36);
  ExactReference ref(s);
  const Vec3 y{0, 1, 3.5};
  const std::vector<Vec3> anc = {{0, 1.98, 0}, {-0.5, 1.2, 0.5}};
  const std::vector<Vec3> xs = {{0, 0, 0}, {-0.9, 0.05, -0.9}, {0.3, 0.6, 0.3}, {-0.98, 1.0, 0.0}};
  int z_tests = 0;
  for (const Vec3& x : xs) {
    KernelBox k{{0.15, 0.15, 0.15}};
    auto r = ref.query(k, x, y, anc, {});
    REQUIRE(r.observer->factor.termwise_le(r.full.factor));
    for (const auto& a : r.ancestors) REQUIRE(a.factor.termwise_le(r.observer->factor));
    auto bf = test::brute_force(ref, k, x, y, anc, 20000, 17 + z_tests);
    CAPTURE(x[0], x[1], x[2], r.observer->factor.to_double(), bf.observer, bf.observer_se);
    REQUIRE(std::fabs(test::zscore(bf.observer, bf.observer_se, r.observer->factor.to_double())) < 4.5);
    for (std::size_t j = 0; j < anc.size(); ++j) {
      CAPTURE(j, r.ancestors[j].factor.to_double(), bf.ancestors[j], bf.ancestors_se[j]);
      REQUIRE(std::fabs(test::zscore(bf.ancestors[j], bf.ancestors_se[j], r.ancestors[j].factor.to_double())) < 4.5);
    }
    ++z_tests;
  }
}

TEST_CASE("Sponza: loads every triangle and answers exact queries", "[shared][sponza]") {
  auto t0 = std::chrono::steady_clock::now();
  Scene s = load_mesh(shared_scene("sponza.obj"));
  REQUIRE(s.triangles.size() == 262205);
  ExactReference ref(s);
  WARN("Sponza load + AABB tree: " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s");
  // Floor points with partial occlusion from the observer (columns, arches) and ancestors high
  // in the atrium; h = 4 scene units.
  const Vec3 y{-80, 25, 5};
  const std::vector<Vec3> anc = {{28.87, 65.63, -28.3}, {-28.12, 87.58, -12.61}};
  const std::vector<std::pair<Vec3, double>> qs = {
      {{-11.11, 0, 13.64}, 4.0}, {{-58.72, 0, -24.22}, 4.0}, {{-105.27, 0, 30.38}, 4.0}, {{-53.84, 0, 30.76}, 4.0}};
  int partial = 0;
  for (const auto& [x, h] : qs) {
    KernelBox k{{h, h, h}};
    auto r = ref.query(k, x, y, anc, {});
    WARN("Sponza exact query at (" << x[0] << ", " << x[1] << ", " << x[2] << "), h = " << h << ": " << r.time_s
                                  << " s, full " << r.full.factor.to_double() << ", observer "
                                  << r.observer->factor.to_double());
    REQUIRE(r.observer->factor.termwise_le(r.full.factor));
    for (const auto& a : r.ancestors) REQUIRE(a.factor.termwise_le(r.observer->factor));
    const double F = r.full.factor.to_double(), D = r.observer->factor.to_double();
    if (D > 0 && D < F) ++partial;
    auto bf = test::brute_force(ref, k, x, y, anc, 4000, 99);
    CAPTURE(D, bf.observer, bf.observer_se);
    REQUIRE(std::fabs(test::zscore(bf.observer, bf.observer_se, D)) < 4.5);
    for (std::size_t j = 0; j < anc.size(); ++j) {
      CAPTURE(j, r.ancestors[j].factor.to_double(), bf.ancestors[j], bf.ancestors_se[j]);
      REQUIRE(std::fabs(test::zscore(bf.ancestors[j], bf.ancestors_se[j], r.ancestors[j].factor.to_double())) < 4.5);
    }
  }
  REQUIRE(partial >= 3);  // the queries exercise real occlusion
}
