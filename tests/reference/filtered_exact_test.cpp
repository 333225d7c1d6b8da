// The exact engine's own floating-point filters (interval prefilters, certified pruning of the
// candidate traversal, kernel integrals as MPFR enclosures) against the plain exact path
// (ExactOptions::filters = false, every such decision by exact arithmetic), on randomized
// near-degenerate scenes: grid-snapped vertices, a floor of shared edges, occluders coplanar with
// the floor or with each other, duplicated triangles, walls standing on the floor, viewpoints on
// grid points (in occluders' planes, at their vertices' height). The results must be equal as
// exact numbers, and their roundings (17 and 30 digits) identical.
#include <catch2/catch.hpp>

#include <random>
#include <sstream>

#include "../test_util.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

struct RandomScene {
  Scene scene;
  KernelBox k;
  Vec3 x{}, y{};
  std::vector<Vec3> ancestors;
  std::string text;  // printed on failure
};

RandomScene random_scene(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  auto grid = [&](int lo, int hi, double step) { return step * double(lo + int(g() % std::uint64_t(hi - lo + 1))); };
  RandomScene r;
  test::SceneText st;
  std::ostringstream& os = st.text;
  auto add = [&](Vec3 a, Vec3 b, Vec3 c) { st.add(a, b, c); };
  st.floor_grid(g, 0.5);  // floor z = 0: shared edges everywhere, side 1/2
  const int n = 2 + int(g() % 5);
  for (int m = 0; m < n; ++m) {
    const int kind = int(g() % 5);
    if (kind == 0) {  // a wall standing on the floor (two triangles sharing an edge), x = const
      const double xw = grid(-4, 4, 0.25), y0 = grid(-4, 0, 0.25), y1 = y0 + grid(1, 4, 0.25), z1 = grid(1, 6, 0.25);
      add({xw, y0, 0}, {xw, y1, 0}, {xw, y1, z1});
      add({xw, y0, 0}, {xw, y1, z1}, {xw, y0, z1});
    } else if (kind == 1) {  // a coplanar piece on the floor (overlaps floor triangles)
      add({grid(-4, 4, 0.25), grid(-4, 4, 0.25), 0}, {grid(-4, 4, 0.25), grid(-4, 4, 0.25), 0},
          {grid(-4, 4, 0.25), grid(-4, 4, 0.25), 0});
    } else if (kind == 2) {  // a horizontal square occluder, two triangles, maybe duplicated
      const double x0 = grid(-4, 3, 0.25), y0 = grid(-4, 3, 0.25), s = grid(1, 3, 0.25), z = grid(1, 6, 0.125);
      add({x0, y0, z}, {x0 + s, y0, z}, {x0 + s, y0 + s, z});
      add({x0, y0, z}, {x0 + s, y0 + s, z}, {x0, y0 + s, z});
      if (g() % 3 == 0) add({x0, y0, z}, {x0 + s, y0, z}, {x0 + s, y0 + s, z});
    } else {  // a tilted triangle on grid points, possibly through the floor
      add({grid(-4, 4, 0.25), grid(-4, 4, 0.25), grid(-2, 6, 0.125)},
          {grid(-4, 4, 0.25), grid(-4, 4, 0.25), grid(-2, 6, 0.125)},
          {grid(-4, 4, 0.25), grid(-4, 4, 0.25), grid(-2, 6, 0.125)});
    }
  }
  const double h = grid(2, 4, 0.25);
  r.k.h = {h, h, h};
  r.x = {grid(-2, 2, 0.25), grid(-2, 2, 0.25), 0};
  // Viewpoints on grid points, heights that meet occluder vertices and planes.
  r.y = {grid(-8, 8, 0.25), grid(-8, 8, 0.25), grid(1, 8, 0.25)};
  for (int a = 0; a < 2; ++a) r.ancestors.push_back({grid(-8, 8, 0.25), grid(-8, 8, 0.25), grid(0, 8, 0.25)});
  os << " h " << h << " x " << r.x[0] << "," << r.x[1] << "," << r.x[2] << " y " << r.y[0] << "," << r.y[1] << ","
     << r.y[2] << " a " << r.ancestors[0][2] << "," << r.ancestors[1][2];
  r.scene = st.scene;
  r.text = os.str();
  return r;
}

void same(const SqrtSum& filtered, const SqrtSum& plain) {
  // the roundings first: the filtered value is still in its enclosure form here
  CHECK(filtered.to_double() == plain.to_double());
  CHECK(filtered.to_decimal(30) == plain.to_decimal(30));
  CHECK(filtered == plain);
}

}  // namespace

TEST_CASE("the filtered exact engine equals the plain exact path on randomized near-degenerate scenes",
          "[reference][filters]") {
  int shadowed = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const RandomScene s = random_scene(seed);
    CAPTURE(seed, s.text);
    ExactReference ref(s.scene);
    ExactOptions fo, po;
    fo.hidden = po.hidden = true;
    po.filters = false;
    const ExactQueryResult f = ref.query(s.k, s.x, s.y, s.ancestors, {}, fo);
    const ExactQueryResult p = ref.query(s.k, s.x, s.y, s.ancestors, {}, po);
    same(f.full.factor, p.full.factor);
    same(f.full.area, p.full.area);
    REQUIRE(f.observer);
    REQUIRE(p.observer);
    same(f.observer->factor, p.observer->factor);
    same(f.observer->area, p.observer->area);
    same(f.hidden->factor, p.hidden->factor);
    same(f.hidden->area, p.hidden->area);
    REQUIRE(f.ancestors.size() == p.ancestors.size());
    for (std::size_t j = 0; j < f.ancestors.size(); ++j) {
      same(f.ancestors[j].factor, p.ancestors[j].factor);
      same(f.ancestors[j].area, p.ancestors[j].area);
    }
    CHECK(f.skipped == p.skipped);
    // exact identities of the filtered path: visible + hidden = full, V(y, x, a) within D(y, x)
    SqrtSum sum = f.observer->factor;
    sum.add(f.hidden->factor);
    CHECK(sum == f.full.factor);
    for (const auto& d : f.ancestors) CHECK(d.area.termwise_le(f.observer->area));
    shadowed += !f.hidden->area.is_zero();
  }
  CHECK(shadowed >= 20);  // the scenes do exercise shadows
}

// An ancestor's shadow that falls only where the observer sees nothing: the filtered pass leaves
// its occluder out unprojected (its shadow misses a box around what y sees), yet the query still
// knows that the ancestor casts on a receiver (no "no occluder" note), as the plain path does.
TEST_CASE("an ancestor's shadow on what the observer cannot see changes nothing, and still counts as cast",
          "[reference][filters]") {
  Scene s;
  auto quad = [&](double x0, double x1, double y0, double y1, double z) {
    s.triangles.push_back({Vec3{x0, y0, z}, Vec3{x1, y0, z}, Vec3{x1, y1, z}});
    s.triangles.push_back({Vec3{x0, y0, z}, Vec3{x1, y1, z}, Vec3{x0, y1, z}});
  };
  quad(-1, 1, -1, 1, 0);         // the floor, B(x) = [-1, 1]^3
  quad(-1.5, 0, -1.5, 1.5, 2);   // from y = (0, 0, 4) its shadow is x <= 0: y sees x in [0, 1]
  quad(2.5, 2.9, -0.5, 0.5, 2);  // from a = (6, 0, 4) its shadow is [-1, -0.2] x [-1, 1]; y's misses the floor
  const Vec3 x{0, 0, 0}, y{0, 0, 4}, a{6, 0, 4};  // a's shadow of the first square misses the floor too
  KernelBox k;
  k.h = {1, 1, 1};
  ExactReference ref(s);
  ExactOptions plain;
  plain.filters = false;
  const ExactQueryResult f = ref.query(k, x, y, {a}, {});
  const ExactQueryResult p = ref.query(k, x, y, {a}, {}, plain);
  REQUIRE(f.observer);
  REQUIRE(f.ancestors.size() == 1);
  CHECK(f.full.factor == test::rational(test::rect_factor_z(x, k.h, -1, 1, -1, 1, 0)));
  CHECK(f.observer->factor == test::rational(test::rect_factor_z(x, k.h, 0, 1, -1, 1, 0)));
  CHECK(f.ancestors[0].factor == f.observer->factor);
  CHECK(f.ancestors[0].area == f.observer->area);
  same(f.ancestors[0].factor, p.ancestors[0].factor);
  CAPTURE(f.skipped);
  CHECK(f.skipped == p.skipped);
  for (const auto& note : f.skipped) CHECK(note.rfind("ancestor_visibility[0]", 0) != 0);
}
