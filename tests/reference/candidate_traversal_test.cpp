// The candidate pool's grouped filter (candidate_traversal.h) against the plain filter it stands
// for: every id through box_may_meet, in order (its planes reordered as it goes, and more of them
// than its local copy holds). Random polytopes (exact half-spaces, and pyramid
// side planes with their interval slack) and random pools of boxes, many of them thin or touching
// a plane, so that the groups' bounds decide near zero.
#include <catch2/catch.hpp>

#include <random>

#include "vkd/candidate_traversal.h"

using namespace vkd;
using namespace vkd::exact_detail;

TEST_CASE("candidate pool: the grouped filter keeps exactly the ids that box_may_meet keeps, in order") {
  std::mt19937_64 g(20261222);
  std::uniform_real_distribution<double> u(-10, 10), w(0, 2);
  const Vec3 M{20, 20, 20};  // every box and viewpoint below lies inside [-M, M]
  std::size_t kept_total = 0, tested_total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    CAPTURE(trial);
    // The boxes of a scene: clustered (consecutive ids near each other, as a mesh's triangles),
    // some flat (zero extent along an axis), some on a grid (touching one another and the planes).
    std::vector<CGAL::Bbox_3> boxes;
    Vec3 c{u(g), u(g), u(g)};
    for (int i = 0; i < 200; ++i) {
      if (i % 13 == 0) c = {u(g), u(g), u(g)};
      Vec3 lo, hi;
      for (int m = 0; m < 3; ++m) {
        lo[m] = trial % 3 == 0 ? std::round(c[m] + w(g) - 1) : c[m] + w(g) - 1;
        hi[m] = (i + m) % 5 == 0 ? lo[m] : lo[m] + (trial % 3 == 0 ? std::round(w(g)) : w(g));
      }
      boxes.emplace_back(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    }
    std::vector<std::size_t> ids;  // a sorted pool of some of them
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (g() % 4 != 0) ids.push_back(i);
    const CandidatePool pool(ids, boxes);
    REQUIRE(pool.groups.size() == (ids.size() + CandidatePool::kGroup - 1) / CandidatePool::kGroup);
    // A polytope: exact half-spaces through grid points (planes that boxes on the grid touch), and
    // side planes of a pyramid from a viewpoint over two points (interval normals and slack).
    std::vector<Halfspace> hs;
    const int nexact = 1 + int(g() % 3);
    for (int k = 0; k < nexact; ++k) {
      Q3 n{Q(std::round(u(g))), Q(std::round(u(g))), Q(std::round(u(g)))};
      if (n[0] == 0 && n[1] == 0 && n[2] == 0) n[0] = 1;
      hs.emplace_back(n, Q3{Q(std::round(u(g))), Q(std::round(u(g))), Q(std::round(u(g)))});
    }
    const Vec3 v{u(g), u(g), u(g)};
    const Q3 a{Q(u(g)), Q(u(g)), Q(u(g))}, b{Q(u(g)), Q(u(g)), Q(u(g))};
    const IVU3 ai{ivu(a[0]), ivu(a[1]), ivu(a[2])}, bi{ivu(b[0]), ivu(b[1]), ivu(b[2])};
    {
      CGAL::Protect_FPU_rounding<true> upward;
      hs.push_back(Halfspace::side(a, b, ai, bi, v, M));
      hs.push_back(Halfspace::side(b, a, bi, ai, v, M));
    }
    if (g() % 2) hs.back().flip();
    std::vector<const Halfspace*> planes;
    for (const Halfspace& h : hs)
      if (g() % 4 != 0) planes.push_back(&h);
    // Some polytopes with more planes than the filter's local copy holds (repeats: the same set).
    if (trial % 7 == 0 && !planes.empty())
      while (planes.size() <= 17) planes.push_back(planes[planes.size() % 3 % planes.size()]);
    const double r = 2 + 8 * w(g);
    const CGAL::Bbox_3 region(c[0] - r, c[1] - r, c[2] - r, c[0] + r, c[1] + r, c[2] + r);
    std::vector<std::size_t> plain, grouped;
    for (std::size_t t : ids)
      if (box_may_meet(planes, region, boxes[t])) plain.push_back(t);
    pool.filter(planes, region, boxes, grouped);
    CAPTURE(planes.size(), ids.size(), plain.size());
    REQUIRE(grouped == plain);
    kept_total += plain.size();
    tested_total += ids.size();
  }
  // Not a trivial comparison: some ids are kept and some are not.
  CHECK(kept_total > 0);
  CHECK(kept_total < tested_total);
}
