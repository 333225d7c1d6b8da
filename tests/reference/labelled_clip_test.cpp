// The exact receivers' labelled box clip (reference/vkd/labelled_clip.h) against the plain one it
// stands for, simplify_ring(PlaneFrame::clip_to_box(...)): the same ring, point for point, over
// random triangles and boxes on a coarse grid (vertices on the box's planes, edges along them,
// triangles wholly inside or outside, both orientations of the frame); and its labels checked
// against the triangle independently: a point labelled vertex v is v's projection, an unlabelled
// one is no vertex's, and an edge labelled with a triangle edge has both ends on that edge's line.
#include <catch2/catch.hpp>

#include <random>
#include <sstream>

#include "vkd/labelled_clip.h"

using namespace vkd;
using namespace vkd::exact_detail;

TEST_CASE("labelled clip: the ring of clip_to_box and simplify_ring, with correct vertex and edge labels") {
  std::mt19937_64 g(20261222);
  auto grid = [&](int n) {
    Q q(long(g() % std::uint64_t(2 * n + 1)) - n, 2);
    q.canonicalize();
    return q;
  };
  std::size_t labelled_edges = 0, labelled_points = 0, clipped = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    QTri t;
    for (auto& p : t)
      for (auto& c : p) c = grid(6);
    PlaneFrame<Q> f;
    if (!f.init(t)) continue;  // degenerate
    Q3 lo, hi;
    for (int m = 0; m < 3; ++m) {
      lo[std::size_t(m)] = grid(3);
      Q w(long(1 + g() % 6), 2);
      w.canonicalize();
      hi[std::size_t(m)] = lo[std::size_t(m)] + w;
    }
    std::array<std::array<bool, 2>, 3> keeps{};
    if (g() % 2)  // some half-planes said to hold the whole triangle, where they do
      for (int m = 0; m < 3; ++m)
        for (int s = 0; s < 2; ++s) {
          bool all = true;
          for (const Q3& p : t) all = all && (s == 0 ? p[std::size_t(m)] >= lo[std::size_t(m)] : p[std::size_t(m)] <= hi[std::size_t(m)]);
          keeps[std::size_t(m)][std::size_t(s)] = all;
        }
    std::ostringstream os;
    for (const Q3& p : t) os << "(" << p[0] << " " << p[1] << " " << p[2] << ") ";
    os << "box " << lo[0] << " " << lo[1] << " " << lo[2] << " / " << hi[0] << " " << hi[1] << " " << hi[2];
    CAPTURE(trial, os.str());
    const QRing tri_ring = f.ccw_ring(t);
    const QRing plain = simplify_ring(f.clip_to_box(tri_ring, lo, hi, keeps));
    const LabelledRing lr = clip_triangle_labelled(f, tri_ring, lo, hi, keeps);
    REQUIRE(lr.ring == plain);
    REQUIRE(lr.lines.size() == lr.ring.size());
    REQUIRE(lr.vertices.size() == lr.ring.size());
    clipped += !plain.empty();
    auto vertex2 = [&](int v) { return QP2{t[std::size_t(v)][std::size_t(f.i)], t[std::size_t(v)][std::size_t(f.j)]}; };
    for (std::size_t k = 0; k < lr.ring.size(); ++k) {
      const int v = lr.vertices[k];
      if (v >= 0) {
        REQUIRE(lr.ring[k] == vertex2(v));
        ++labelled_points;
      } else {
        for (int w = 0; w < 3; ++w) REQUIRE(lr.ring[k] != vertex2(w));
      }
      const int e = lr.lines[k];
      if (e >= 0) {
        const QP2 a = vertex2(e), b = vertex2((e + 1) % 3);
        REQUIRE(cross2(a, b, lr.ring[k]) == 0);
        REQUIRE(cross2(a, b, lr.ring[(k + 1) % lr.ring.size()]) == 0);
        ++labelled_edges;
      }
    }
  }
  // Not vacuous: many clipped rings, with labelled points and edges.
  CHECK(clipped > 500);
  CHECK(labelled_points > 100);
  CHECK(labelled_edges > 500);
}
