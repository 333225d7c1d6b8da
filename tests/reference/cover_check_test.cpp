// The exact engine's point-free cover check (reference/vkd/cover_check.h): receivers hidden by a
// union of occluders, decided without an arrangement, against closed forms and against the plain
// exact path (ExactOptions::filters = false: no guide, no check, every shadow arranged); and the
// check alone, given every occluder of random scenes, against that path's visible area.
// Degeneracies on purpose: a fan of triangles whose side lines all meet at one point (on the
// receivers' shared diagonal), edge midpoints (T-junctions), occluder patches with shared edges,
// folds, holes, and patches that dip through the receivers' plane.
#include <catch2/catch.hpp>

#include <random>
#include <sstream>

#include "../test_util.h"
#include "vkd/cover_check.h"
#include "vkd/exact_domains.h"
#include "vkd/plane_frame.h"

using namespace vkd;

namespace {

// The floor square [-1/2, 1/2]^2 (z = 0) in two triangles sharing the diagonal (-1/2,-1/2)-(1/2,1/2),
// and above it, at z = 2, the square [-1/2, 1/2]^2 in a fan of 8 triangles around its centre
// (corners and edge midpoints). From y = (0, 0, 4) the fan's shadow on the floor is [-1, 1]^2.
Scene fan_scene(bool drop_one) {
  Scene s;
  s.triangles.push_back({Vec3{-0.5, -0.5, 0}, Vec3{0.5, -0.5, 0}, Vec3{0.5, 0.5, 0}});
  s.triangles.push_back({Vec3{-0.5, -0.5, 0}, Vec3{0.5, 0.5, 0}, Vec3{-0.5, 0.5, 0}});
  const Vec3 c{0, 0, 2};
  const std::vector<Vec3> rim = {{0.5, 0, 2},  {0.5, 0.5, 2},   {0, 0.5, 2},  {-0.5, 0.5, 2},
                                 {-0.5, 0, 2}, {-0.5, -0.5, 2}, {0, -0.5, 2}, {0.5, -0.5, 2}};
  for (std::size_t m = 0; m < rim.size(); ++m) {
    if (drop_one && m == 0) continue;  // the wedge (0,0)-(1/2,0)-(1/2,1/2): its shadow is x >= y >= 0 on the floor
    s.triangles.push_back({c, rim[m], rim[(m + 1) % rim.size()]});
  }
  return s;
}

// The fan's query: the box B(x) around the floor square, the observer above the fan.
const Vec3 kFanX{0, 0, 0}, kFanY{0, 0, 4};
KernelBox fan_box() {
  KernelBox k;
  k.h = {0.75, 0.75, 0.75};
  return k;
}

// The same query on the plain exact path (no guide, no cover check).
ExactQueryResult plain_query(const ExactReference& ref, const KernelBox& k, const Vec3& x, const Vec3& y) {
  ExactOptions plain;
  plain.filters = false;
  return ref.query(k, x, y, {}, {}, plain);
}

void same(const SqrtSum& checked, const SqrtSum& plain) {
  CHECK(checked.to_decimal(30) == plain.to_decimal(30));
  CHECK(checked == plain);
}

}  // namespace

TEST_CASE("a fan of occluders hides the floor square: decided without an arrangement", "[reference][cover]") {
  const Scene s = fan_scene(false);
  ExactReference ref(s);
  const KernelBox k = fan_box();
  const Vec3 &x = kFanX, &y = kFanY;
  const ExactQueryResult r = ref.query(k, x, y, {}, {});
  REQUIRE(r.observer);
  CHECK(r.full.factor == test::rational(test::rect_factor_z(x, k.h, -0.5, 0.5, -0.5, 0.5, 0)));
  CHECK(r.observer->factor.is_zero());
  CHECK(r.observer->area.is_zero());
  // Both floor triangles are hidden by no single fan triangle; the guide's proposal is decided by
  // the cover check alone: no arrangement is built.
  CHECK(r.stats.receivers == 2);
  CHECK(r.stats.arrangements == 0);
  const ExactQueryResult p = plain_query(ref, k, x, y);
  CHECK(p.stats.arrangements > 0);
  same(r.observer->factor, p.observer->factor);
}

TEST_CASE("the fan with one wedge missing: the floor sees exactly that wedge's shadow", "[reference][cover]") {
  const Scene s = fan_scene(true);
  ExactReference ref(s);
  const KernelBox k = fan_box();
  const Vec3 &x = kFanX, &y = kFanY;
  const ExactQueryResult r = ref.query(k, x, y, {}, {});
  REQUIRE(r.observer);
  // The visible part is the triangle 0 <= y <= x <= 1/2: half of the square [0, 1/2]^2, and the
  // kernel is symmetric in x and y.
  CHECK(r.observer->factor == test::rational(test::rect_factor_z(x, k.h, 0, 0.5, 0, 0.5, 0) / 2));
  CHECK(r.observer->area == test::rational(mpq_class(1, 8)));
  same(r.observer->factor, plain_query(ref, k, x, y).observer->factor);
}

TEST_CASE("random occluder patches over a floor: the checked engine equals the plain exact path", "[reference][cover]") {
  int hidden_somewhere = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    std::mt19937_64 g(seed);
    auto pick = [&](int lo, int hi) { return lo + int(g() % std::uint64_t(hi - lo + 1)); };
    test::SceneText st;
    std::ostringstream& os = st.text;
    auto add = [&](Vec3 a, Vec3 b, Vec3 c) { st.add(a, b, c); };
    st.floor_grid(g, 0.25);  // the floor: quads of side 1/4 around the origin
    // One or two roofs: an n x n grid of quads with heights on a grid (folds; some vertices
    // below the floor, so that triangles cross the receivers' plane), a few quads left out.
    const int roofs = pick(1, 2);
    for (int rf = 0; rf < roofs; ++rf) {
      const int n = pick(2, 4);
      const double step = 0.125 * pick(2, 4), ox = -0.5 * step * n + 0.125 * pick(-2, 2), oy = -0.5 * step * n + 0.125 * pick(-2, 2);
      std::vector<std::vector<double>> z(std::size_t(n + 1), std::vector<double>(std::size_t(n + 1)));
      const double base = 0.25 * pick(2, 6);
      for (auto& row : z)
        for (double& v : row) v = base + 0.125 * pick(-3, 3) * (g() % 4 == 0 ? 6 : 1);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if (g() % 7 == 0) continue;  // a hole
          const Vec3 p00{ox + step * i, oy + step * j, z[i][j]}, p10{ox + step * (i + 1), oy + step * j, z[i + 1][j]};
          const Vec3 p01{ox + step * i, oy + step * (j + 1), z[i][j + 1]}, p11{ox + step * (i + 1), oy + step * (j + 1), z[i + 1][j + 1]};
          add(p00, p10, p11);
          add(p00, p11, p01);
        }
    }
    KernelBox k;
    k.h = {0.5, 0.5, 0.25};
    const Vec3 x{0.125 * pick(-2, 2), 0.125 * pick(-2, 2), 0};
    const Vec3 y{0.25 * pick(-4, 4), 0.25 * pick(-4, 4), 0.5 * pick(5, 10)};
    const std::vector<Vec3> anc = {{0.25 * pick(-4, 4), 0.25 * pick(-4, 4), 0.5 * pick(3, 10)}};
    os << " x " << x[0] << "," << x[1] << " y " << y[0] << "," << y[1] << "," << y[2] << " a " << anc[0][0] << ","
       << anc[0][1] << "," << anc[0][2];
    CAPTURE(seed, os.str());
    const Scene& s = st.scene;
    ExactReference ref(s);
    ExactOptions plain;
    plain.filters = false;
    const ExactQueryResult f = ref.query(k, x, y, anc, {});
    const ExactQueryResult p = ref.query(k, x, y, anc, {}, plain);
    REQUIRE(f.observer);
    REQUIRE(p.observer);
    same(f.full.factor, p.full.factor);
    same(f.observer->factor, p.observer->factor);
    same(f.observer->area, p.observer->area);
    REQUIRE(f.ancestors.size() == 1);
    same(f.ancestors[0].factor, p.ancestors[0].factor);
    same(f.ancestors[0].area, p.ancestors[0].area);
    hidden_somewhere += f.stats.arrangements < p.stats.arrangements;
  }
  CHECK(hidden_somewhere >= 10);  // the guide and the check do decide receivers hidden here
}

TEST_CASE("the cover check alone says hidden exactly when the plain exact path sees nothing of the receiver",
          "[reference][cover]") {
  int hidden = 0, seen = 0, gave_up = 0;
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    std::mt19937_64 g(seed + 1000);
    auto pick = [&](int lo, int hi) { return lo + int(g() % std::uint64_t(hi - lo + 1)); };
    auto grid = [&](int lo, int hi) { return 0.125 * pick(lo, hi); };
    test::SceneText st;
    std::ostringstream& os = st.text;
    auto add = [&](Vec3 a, Vec3 b, Vec3 c) { st.add(a, b, c); };
    // The receiver: triangle 0, in z = 0, on grid points.
    Vec3 r0, r1, r2;
    do {
      r0 = {grid(-4, 4), grid(-4, 4), 0}, r1 = {grid(-4, 4), grid(-4, 4), 0}, r2 = {grid(-4, 4), grid(-4, 4), 0};
    } while ((r1[0] - r0[0]) * (r2[1] - r0[1]) - (r1[1] - r0[1]) * (r2[0] - r0[0]) == 0);
    add(r0, r1, r2);
    const Vec3 v{grid(-8, 8), grid(-8, 8), pick(0, 5) == 0 ? -grid(4, 16) : grid(4, 16)};
    // A roof over it (grid of quads, heights on a grid, folds, holes, vertices through z = 0 and
    // at v's height), occluders sharing the receiver's vertices, and loose triangles (coplanar
    // with the receiver, behind it, through it).
    const int n = pick(2, 4);
    const double step = 0.125 * pick(3, 6), ox = -0.5 * step * n, oy = -0.5 * step * n;
    std::vector<std::vector<double>> z(std::size_t(n + 1), std::vector<double>(std::size_t(n + 1)));
    for (auto& row : z)
      for (double& h : row) h = pick(0, 9) == 0 ? v[2] : pick(0, 7) == 0 ? -grid(1, 4) : grid(2, 12) * (v[2] > 0 ? 1 : -1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (pick(0, 9) == 0) continue;
        const Vec3 p00{ox + step * i, oy + step * j, z[i][j]}, p10{ox + step * (i + 1), oy + step * j, z[i + 1][j]};
        const Vec3 p01{ox + step * i, oy + step * (j + 1), z[i][j + 1]}, p11{ox + step * (i + 1), oy + step * (j + 1), z[i + 1][j + 1]};
        if (g() % 2) add(p00, p10, p11), add(p00, p11, p01);
        else add(p00, p10, p01), add(p10, p11, p01);
      }
    for (int m = pick(0, 3); m > 0; --m) {
      const Vec3 shared = pick(0, 2) == 0 ? r0 : pick(0, 1) ? r1 : r2;
      const double zc = pick(0, 3) == 0 ? 0.0 : grid(-8, 8);
      add(pick(0, 1) ? shared : Vec3{grid(-6, 6), grid(-6, 6), zc}, {grid(-6, 6), grid(-6, 6), zc},
          {grid(-6, 6), grid(-6, 6), grid(-8, 8)});
    }
    os << " v " << v[0] << "," << v[1] << "," << v[2];
    CAPTURE(seed, os.str());
    // The truth: the plain exact path's visible area of triangle 0 (the box holds all of it).
    const Scene& s = st.scene;
    ExactReference ref(s);
    KernelBox k;
    k.h = {1, 1, 0.5};
    ExactOptions plain;
    plain.filters = false;
    plain.keep_pieces = true;
    plain.ancestors = false;
    const ExactQueryResult p = ref.query(k, Vec3{0, 0, 0}, v, {}, {}, plain);
    REQUIRE(p.observer);
    SqrtSum seen_area;
    for (const DomainPiece& piece : p.observer->pieces)
      if (piece.triangle == 0) seen_area.add(piece.area);
    // The check, given every other triangle.
    const std::array<std::array<mpq_class, 3>, 3> tri = {
        std::array<mpq_class, 3>{r0[0], r0[1], r0[2]}, {r1[0], r1[1], r1[2]}, {r2[0], r2[1], r2[2]}};
    PlaneFrame<mpq_class> frame;
    REQUIRE(frame.init(tri));
    const std::vector<Pt2<mpq_class>> ring = frame.ccw_ring(tri);
    const std::vector<Vec3> points = frame.N[frame.k] < 0 ? std::vector<Vec3>{r0, r2, r1} : std::vector<Vec3>{r0, r1, r2};
    CoverCheck check(frame, ring, points, v);
    bool decided = true;
    for (std::size_t t = 1; t < s.triangles.size() && decided; ++t) decided = check.subtract(s.triangles[t], 1000);
    if (!decided) {
      ++gave_up;
      continue;
    }
    CHECK(check.empty() == seen_area.is_zero());
    (check.empty() ? hidden : seen) += 1;
  }
  CHECK(hidden >= 20);
  CHECK(seen >= 20);
  CHECK(gave_up <= 15);
}
