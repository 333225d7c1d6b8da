// float-split against the exact reference: on every repository and stiff case, and on seeded
// random scenes (a floor of quads with shared edges, walls standing on it, coplanar pieces lying
// on it, floating triangles: grid-snapped, so that edges meet and planes coincide exactly), its
// factors must have no failure and lie within 1e-12 (cases) or 1e-9 (random scenes) of the exact
// ones, relative to the exact factor (an exact zero: to the full factor).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>

#include "fast/embree_scene.h"
#include "fast/float_split.h"
#include "fast/triangle_bvh.h"
#include "vkd/case.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

// The factors (full, observer, ancestors) of the exact reference and of float-split, compared.
void compare(const Scene& scene, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
             const std::vector<Vec3>& anc, double rtol, const std::string& what) {
  ExactReference ref(scene);
  const std::vector<double> e = rounded_factors(ref.query(k, x, y, anc, {}));
  fast::EmbreeScene rays(scene.triangles);
  const fast::TriangleBvh bvh(scene.triangles);
  const fast::FloatSplitEstimate fs = fast::float_split({scene.triangles, rays, &bvh}, k, x, y, anc);
  const std::vector<double> f = fast::factor_values(fs.estimate);
  CAPTURE(what, x[0], x[1], x[2], k.h[0], k.h[1], k.h[2]);
  std::string failures;
  for (const auto& m : fs.failures) failures += m + "; ";
  CAPTURE(failures);
  CHECK(fs.failures.empty());
  REQUIRE(f.size() == e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    CAPTURE(i, e[i], f[i]);
    CHECK(std::fabs(f[i] - e[i]) <= rtol * (e[i] != 0 ? std::fabs(e[i]) : e[0]));
  }
}

}  // namespace

TEST_CASE("float-split equals exact to 1e-12 on every repository and stiff case", "[fast][float-split]") {
  namespace fs = std::filesystem;
  std::vector<std::string> files;  // cases/cornell uses the shared Cornell box: the [shared] test below
  for (const char* dir : {"cases/default", "cases/half", "cases/occlusion", "cases/shutter", "cases/stiff"})
    for (const auto& e : fs::directory_iterator(std::string(VKD_SOURCE_DIR) + "/" + dir))
      if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() > 25);
  for (const std::string& file : files) {
    const Case c = load_case(file);
    for (const Query& q : c.queries) compare(c.scene, c.kernel, q.x, c.observer, q.ancestors, 1e-12, file);
  }
}

TEST_CASE("float-split equals exact to 1e-9 on random grid-snapped scenes", "[fast][float-split]") {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 g(seed);
    auto grid = [&](int lo, int hi) { return 0.25 * double(lo + int(g() % std::uint64_t(hi - lo + 1))); };
    Scene s;
    for (int i = -4; i < 4; ++i)  // floor z = 0: quads of side 1/2, split either way
      for (int j = -4; j < 4; ++j) {
        const double x0 = 0.5 * i, y0 = 0.5 * j, x1 = x0 + 0.5, y1 = y0 + 0.5;
        if (g() % 2) s.triangles.push_back({{{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}}}), s.triangles.push_back({{{x0, y0, 0}, {x1, y1, 0}, {x0, y1, 0}}});
        else s.triangles.push_back({{{x0, y0, 0}, {x1, y0, 0}, {x0, y1, 0}}}), s.triangles.push_back({{{x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}}});
      }
    const int n = 4 + int(g() % 12);
    for (int m = 0; m < n; ++m) {
      const int kind = int(g() % 4);
      if (kind == 0) {  // a wall on the floor, two triangles sharing an edge
        const double xw = grid(-8, 8), y0 = grid(-8, 4), y1 = y0 + grid(1, 6), z1 = grid(1, 6);
        s.triangles.push_back({{{xw, y0, 0}, {xw, y1, 0}, {xw, y1, z1}}});
        s.triangles.push_back({{{xw, y0, 0}, {xw, y1, z1}, {xw, y0, z1}}});
      } else if (kind == 1) {  // coplanar with the floor
        s.triangles.push_back({{{grid(-8, 8), grid(-8, 8), 0}, {grid(-8, 8), grid(-8, 8), 0}, {grid(-8, 8), grid(-8, 8), 0}}});
      } else {  // floating
        s.triangles.push_back({{{grid(-8, 8), grid(-8, 8), grid(1, 8)}, {grid(-8, 8), grid(-8, 8), grid(1, 8)},
                                {grid(-8, 8), grid(-8, 8), grid(1, 8)}}});
      }
    }
    const KernelBox k{{grid(2, 6), grid(2, 6), grid(1, 4)}};
    const Vec3 x{grid(-4, 4), grid(-4, 4), 0}, y{grid(-12, 12), grid(-12, 12), grid(9, 16)};
    const std::vector<Vec3> anc{{grid(-12, 12), grid(-12, 12), grid(9, 16)}, {grid(-12, 12), grid(-12, 12), grid(3, 9)}};
    std::ostringstream os;
    os << "seed " << seed << ", " << s.triangles.size() << " triangles";
    compare(s, k, x, y, anc, 1e-9, os.str());
  }
}

TEST_CASE("float-split equals exact to 1e-12 on cases/cornell (the shared Cornell box)", "[shared][cornell][float-split]") {
  const Case c = load_case(std::string(VKD_SOURCE_DIR) + "/cases/cornell/case.json");
  for (const Query& q : c.queries) compare(c.scene, c.kernel, q.x, c.observer, q.ancestors, 1e-12, "cases/cornell");
}

TEST_CASE("float-split equals exact to 1e-9 on Sponza pixels, with no failure", "[shared][sponza][float-split]") {
  const char* env = std::getenv("VKD_SHARED_DIR");
  const Scene s = load_mesh(std::string(env ? env : VKD_SHARED_DIR) + "/scenes/sponza.obj");
  // First hits of the bench's 256 x 256 image camera (tools/bench/run sponza-image), h = 2. The
  // first one is a receiver with a near-duplicate vertex in a shadow's clipped ring (a tiny edge
  // of arbitrary direction once cut a visible part away: 7.8e-5 relative); the second had
  // factors of exact 0 and 7.7e-4 where gaps of rounding width between shadows counted.
  const Vec3 y{-80, 25, 5};
  const std::vector<Vec3> anc{{28.87, 65.63, -28.3}, {-28.12, 87.58, -12.61}};
  const KernelBox k{{2, 2, 2}};
  for (const Vec3& x : {Vec3{-24.616177044602246, 6.523356086795012, 15.343773188644876},
                        Vec3{-10.840375638894159, 27.77049108384817, -27.68323464468532}})
    compare(s, k, x, y, anc, 1e-9, "sponza");
}

TEST_CASE("float-split: no ancestor shadow is cast on a piece the observer cannot see", "[fast][float-split]") {
  // The floor square [-1, 1]^2 (B(x) = [-1, 1]^3), hidden from y = (0, 0, 4) by the square
  // [-3, 3]^2 at z = 2. From a = (0, 0, 3) a triangle reaches within 1e-12 of a's level above the
  // floor: a shadow projected from the apex, which float-split reports as a failure and which makes
  // the piece unshadowed. Cast after the observer's shadows have closed the piece, it is never cast:
  // no failure, and every factor but the full one is exactly 0, as exactly.
  Scene s;
  auto quad = [&](double x0, double x1, double y0, double y1, double z) {
    s.triangles.push_back({Vec3{x0, y0, z}, Vec3{x1, y0, z}, Vec3{x1, y1, z}});
    s.triangles.push_back({Vec3{x0, y0, z}, Vec3{x1, y1, z}, Vec3{x0, y1, z}});
  };
  quad(-1, 1, -1, 1, 0);
  quad(-3, 3, -3, 3, 2);
  s.triangles.push_back({Vec3{-0.1, 0, 3 - 1e-12}, Vec3{0.1, 0, 3 - 1e-12}, Vec3{0, 0.05, 2.5}});
  KernelBox k;
  k.h = {1, 1, 1};
  const Vec3 x{0, 0, 0}, y{0, 0, 4}, a{0, 0, 3};
  fast::EmbreeScene rays(s.triangles);
  const fast::TriangleBvh bvh(s.triangles);
  const fast::FloatSplitEstimate fs = fast::float_split({s.triangles, rays, &bvh}, k, x, y, {a});
  std::string failures;
  for (const auto& m : fs.failures) failures += m + "; ";
  CAPTURE(failures);
  CHECK(fs.failures.empty());
  const std::vector<double> f = fast::factor_values(fs.estimate);
  REQUIRE(f.size() == 3);
  CHECK(f[0] == Approx(0.75).epsilon(1e-14));  // (27/64) (4/3)^2
  CHECK(f[1] == 0);
  CHECK(f[2] == 0);
  // Seen from a alone (no observer in the way), the same triangle is an apex failure: the test
  // does reach that case.
  const fast::FloatSplitEstimate alone = fast::float_split({s.triangles, rays, &bvh}, k, x, a, {});
  CHECK_FALSE(alone.failures.empty());
}
