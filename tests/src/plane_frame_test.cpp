#include "vkd/plane_frame.h"

#include <catch2/catch.hpp>
#include <gmpxx.h>

#include <random>

#include "vkd/split_visibility.h"  // ring_area2

using namespace vkd;
using Q = mpq_class;
using Q3 = std::array<Q, 3>;

namespace {

// Independent of PlaneFrame: the triangle clipped by the six half-spaces of the box in 3-D
// (Sutherland-Hodgman on exact points), as a list of 3-D points.
std::vector<Q3> clip3_box(std::vector<Q3> poly, const Q3& lo, const Q3& hi) {
  for (int m = 0; m < 3; ++m)
    for (int s = 0; s < 2; ++s) {
      auto f = [&](const Q3& p) { return s == 0 ? Q(p[m] - lo[m]) : Q(hi[m] - p[m]); };
      std::vector<Q3> out;
      for (std::size_t a = 0; a < poly.size(); ++a) {
        const Q3 &P = poly[a], &R = poly[(a + 1) % poly.size()];
        const Q fp = f(P), fr = f(R);
        if (fp >= 0) out.push_back(P);
        if ((fp > 0 && fr < 0) || (fp < 0 && fr > 0)) {
          const Q t = fp / (fp - fr);
          out.push_back({P[0] + t * (R[0] - P[0]), P[1] + t * (R[1] - P[1]), P[2] + t * (R[2] - P[2])});
        }
      }
      poly = out;
    }
  return poly;
}

}  // namespace

TEST_CASE("box clip: skipped planes that hold the triangle change nothing; areas match a 3-D clip",
          "[plane_frame]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  std::uniform_int_distribution<int> G(-6, 6);  // grid coordinates: vertices on box planes too
  int skipped = 0, cut = 0;
  for (int it = 0; it < 400; ++it) {
    std::array<Q3, 3> tri;
    for (auto& p : tri)
      for (int m = 0; m < 3; ++m) {
        p[m] = it % 2 ? Q(U(rng)) : Q(G(rng), 4);
        p[m].canonicalize();
      }
    PlaneFrame<Q> f;
    if (!f.init(tri)) continue;
    const Q3 lo{-1, Q(-3, 4), -1}, hi{1, 1, Q(1, 2)};
    // keeps[m][s]: every vertex is on the inner side of that plane (closed).
    std::array<std::array<bool, 2>, 3> keeps;
    for (int m = 0; m < 3; ++m) {
      keeps[m][0] = tri[0][m] >= lo[m] && tri[1][m] >= lo[m] && tri[2][m] >= lo[m];
      keeps[m][1] = tri[0][m] <= hi[m] && tri[1][m] <= hi[m] && tri[2][m] <= hi[m];
      skipped += keeps[m][0] + keeps[m][1];
    }
    const std::vector<Pt2<Q>> ring = f.ccw_ring(tri);
    const std::vector<Pt2<Q>> all = f.clip_to_box(ring, lo, hi);
    const std::vector<Pt2<Q>> fast = f.clip_to_box(ring, lo, hi, keeps);
    CAPTURE(it, tri[0][0].get_str(), tri[0][1].get_str(), tri[0][2].get_str(), tri[1][0].get_str(), tri[1][1].get_str(),
            tri[1][2].get_str(), tri[2][0].get_str(), tri[2][1].get_str(), tri[2][2].get_str());
    REQUIRE(fast == all);
    // The projected 3-D clip has the same area (projection coordinates; zero when nothing is left).
    std::vector<Pt2<Q>> proj;
    for (const Q3& p : clip3_box({tri[0], tri[1], tri[2]}, lo, hi)) proj.push_back(f.project(p));
    const Q a3 = proj.size() >= 3 ? Q(abs(ring_area2(proj))) : Q(0);
    const Q a2 = all.size() >= 3 ? ring_area2(all) : Q(0);
    REQUIRE(a2 >= 0);
    REQUIRE(a2 == a3);
    if (a2 > 0 && a2 < abs(ring_area2(ring))) ++cut;
    // Every vertex of the clip lies in the box once lifted.
    for (const auto& q : a2 > 0 ? all : std::vector<Pt2<Q>>{}) {
      const Q3 p = f.lift(q);
      for (int m = 0; m < 3; ++m) REQUIRE((p[m] >= lo[m] && p[m] <= hi[m]));
    }
  }
  // Both cases are exercised: planes skipped, and triangles really cut.
  REQUIRE(skipped > 200);
  REQUIRE(cut > 50);
}
