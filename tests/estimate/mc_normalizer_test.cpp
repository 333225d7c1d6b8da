// McNormalizer: the Monte Carlo factors in the density estimate. mc-cv is exact with zero stderr
// where nothing is occluded; with occlusion, E from mc and mc-cv lies within 4 of its propagated
// standard errors of E with exact factors, at several points (the exact estimator is the reference).
#include "estimate/mc_normalizer.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "../test_util.h"
#include "estimate/density_estimate.h"
#include "fast/embree_scene.h"

using namespace vkd;
using vkd::test::rect_z;

TEST_CASE("mc-cv normalization is exact without occluders", "[estimate][mc]") {
  Scene s;
  s.triangles = rect_z(-4, 4, -4, 4, 0);
  ExactReference ref(s);
  ExactNormalizer exact(ref);
  McNormalizer cv(ref, Normalization::McCv, 256, 1);
  const KernelBox k{{0.5, 0.5, 0.5}};
  const Vec3 x{0.1, -0.2, 0}, y{0.3, 0.4, 2};
  const std::vector<Vec3> anc = {{1, 1, 1}, {-2, 0, 3}};
  Factors e = exact.factors(k, x, 0, y, true, anc), m = cv.factors(k, x, 0, y, true, anc);
  CHECK(m.tangent == e.tangent);
  CHECK(m.observer == Approx(e.observer).epsilon(1e-12));
  CHECK(m.observer_stderr == 0);
  REQUIRE(m.ancestors.size() == 2);
  for (int j = 0; j < 2; ++j) {
    CHECK(m.ancestors[j] == Approx(e.ancestors[j]).epsilon(1e-12));
    CHECK(m.ancestors_stderr[j] == 0);
  }
  CHECK_THROWS_AS(McNormalizer(ref, Normalization::Exact, 16, 0), std::invalid_argument);
  CHECK_THROWS_AS(McNormalizer(ref, Normalization::Mc, 0, 0), InputError);
  CHECK(std::string(make_normalizer(ref, Normalization::Exact, 0, 0)->name()) == "exact");
  CHECK(std::string(make_normalizer(ref, Normalization::Mc, 4, 0)->name()) == "mc");
  CHECK(std::string(make_normalizer(ref, Normalization::McCv, 4, 0)->name()) == "mc-cv");
}

TEST_CASE("McNormalizer: a shared Embree scene gives the factors of its own scene", "[estimate][mc]") {
  Scene s;
  s.triangles = rect_z(-4, 4, -4, 4, 0);
  auto sq = rect_z(-0.3, -0.1, -0.2, 0.2, 0.6);
  s.triangles.insert(s.triangles.end(), sq.begin(), sq.end());
  ExactReference ref(s);
  const fast::EmbreeScene rays(s.triangles);
  const KernelBox k{{0.5, 0.5, 0.5}};
  const Vec3 x{-0.2, 0.0, 0}, y{-1.5, 0.2, 1.2};
  const std::vector<Vec3> anc = {{1, 1, 1}, {-0.2, 0, 3}};
  for (Normalization n : {Normalization::Mc, Normalization::McCv}) {
    McNormalizer own(ref, n, 64, 5), shared(ref, n, 64, 5, &rays);
    Factors a = own.factors(k, x, 0, y, true, anc), b = shared.factors(k, x, 0, y, true, anc);
    CHECK(a.observer == b.observer);
    CHECK(a.observer_stderr == b.observer_stderr);
    CHECK(a.ancestors == b.ancestors);
    CHECK(a.ancestors_stderr == b.ancestors_stderr);
  }
  const fast::EmbreeScene other(rect_z(-4, 4, -4, 4, 0));
  CHECK_THROWS_AS(McNormalizer(ref, Normalization::Mc, 64, 5, &other), std::invalid_argument);
}

TEST_CASE("Monte Carlo normalization: E within its propagated stderr of the exact estimate", "[estimate][mc][statistics]") {
  // floor, a wall standing on it at x = 0.1 and a square occluder above: D(y, x) and V are cut
  Scene s;
  s.triangles = rect_z(-4, 4, -4, 4, 0);
  s.triangles.push_back({{{0.1, -4, 0}, {0.1, 4, 0}, {0.1, 4, 1}}});
  s.triangles.push_back({{{0.1, -4, 0}, {0.1, 4, 1}, {0.1, -4, 1}}});
  auto sq = rect_z(-0.3, -0.1, -0.2, 0.2, 0.6);
  s.triangles.insert(s.triangles.end(), sq.begin(), sq.end());
  ExactReference ref(s);
  std::vector<Photon> ph;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) {
      const double px = -0.45 + 0.15 * i, py = -0.45 + 0.15 * j;
      if (px > 0.1) continue;
      ph.push_back({{px, py, 0}, {-1.0 + 0.1 * j, 0.2, 1.5}, 1.0 + 0.1 * i, 0});  // all on the floor (triangle 0 or 1: tri only matters for exclusion)
    }
  PhotonMap map(ph);
  const KernelBox k{{0.5, 0.5, 0.5}};
  const Vec3 y{-1.5, 0.2, 1.2};
  ExactNormalizer exact(ref);
  for (Normalization method : {Normalization::Mc, Normalization::McCv}) {
    McNormalizer mc(ref, method, 512, 11);
    DensityEstimator de(ref, exact, k, y, map), dm(ref, mc, k, y, map);
    const std::vector<Stage> st = {Stage::VONO, Stage::VONOVA, Stage::VONOVANA};
    int checked = 0;
    for (const Vec3& x : {Vec3{-0.2, 0.0, 0}, Vec3{0.0, 0.1, 0}, Vec3{-0.35, -0.1, 0}}) {
      PointEstimate a = de.estimate(x, st), b = dm.estimate(x, st);
      for (Stage t : st) {
        const StageEstimate &ea = *a.stages[std::size_t(t)], &eb = *b.stages[std::size_t(t)];
        INFO(normalization_name(method) << " stage " << kStageNames[std::size_t(t)] << " exact " << ea.E << " mc " << eb.E << " se " << eb.E_stderr);
        CHECK(ea.E_stderr == 0);
        if (eb.E_stderr == 0) {
          CHECK(eb.E == Approx(ea.E).epsilon(1e-9));
        } else {
          CHECK(std::fabs(eb.E - ea.E) < 4 * eb.E_stderr);
          CHECK(eb.E_stderr < 0.2 * std::fabs(ea.E));
          ++checked;
        }
      }
    }
    // The occluders make mc stochastic; mc-cv's shadow fragments make it exact here (zero
    // stderr: checked to 1e-9 above), and where it is stochastic the first branch checks it.
    if (method == Normalization::Mc) CHECK(checked > 0);
  }
}
