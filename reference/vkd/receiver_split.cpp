// receiver_split.cpp: the visible and hidden parts of one receiver: one arrangement of its
// boundary (or of an earlier visible region) and the surviving shadow edges, faces labelled by
// winding numbers (winding_arrangement.h), fenced where a seed of known winding allows; each
// visible or hidden face integrated (see exact_engine.h for the engine's other steps).
#include "vkd/exact_engine.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace vkd {

namespace {

// Bounds (x lo, x hi, y lo, y hi) of a visible region in its receiver's frame (its vertices'
// interval bounds): they hold the region. Empty when they enclose no area.
std::optional<std::array<double, 4>> region_bounds(const VisibleRegion& g) {
  std::array<double, 4> b{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
  for (const auto& e : g.edges)
    for (const EP2* p : {&e.first, &e.second}) {
      const auto& a = CGAL::approx(*p);
      b[0] = std::min(b[0], a.x().inf()), b[1] = std::max(b[1], a.x().sup());
      b[2] = std::min(b[2], a.y().inf()), b[3] = std::max(b[3], a.y().sup());
    }
  if (!(b[0] < b[1] && b[2] < b[3])) return std::nullopt;
  return b;
}

// The same box as a counter-clockwise polygon of point intervals.
std::vector<IV2> box_polygon(const std::array<double, 4>& b) {
  return {{IVU(b[0]), IVU(b[2])}, {IVU(b[1]), IVU(b[2])}, {IVU(b[1]), IVU(b[3])}, {IVU(b[0]), IVU(b[3])}};
}

// The box b widened on every side by a power of two near 1/256 of its extent (so that its sides
// stay clear of the edges of what it was drawn around). It holds b: x - m with m > 0 rounds to a
// double <= x, and x + m to one >= x.
std::array<double, 4> widened(const std::array<double, 4>& b) {
  const double m = std::ldexp(1.0, std::ilogb(std::max(b[1] - b[0], b[3] - b[2])) - 8);
  return {b[0] - m, b[1] + m, b[2] - m, b[3] + m};
}

}  // namespace

namespace exact_detail {

std::vector<IV2> box_around(const VisibleRegion& g) {
  const std::optional<std::array<double, 4>> b = region_bounds(g);
  return b ? box_polygon(*b) : std::vector<IV2>{};
}

}  // namespace exact_detail

std::optional<WindingSeed> ExactReference::Impl::fence(const Receiver& r, const std::vector<const ShadowSet*>& sets,
                                                       const VisibleRegion* within, std::size_t receiver_curves,
                                                       std::vector<WCurve>& curves) const {
  if (!r.filters) return std::nullopt;
  std::array<double, 4> b;  // a box that holds the fence
  QP2 centre;
  std::vector<IV2> fence_iv;  // the fence's corners as intervals (counter-clockwise)
  if (within) {
    const std::optional<std::array<double, 4>> rb = region_bounds(*within);
    if (!rb) return std::nullopt;
    b = widened(*rb);
    centre = {(Q(b[0]) + b[1]) / 2, (Q(b[2]) + b[3]) / 2};
    fence_iv = box_polygon(b);
    // The centre on no edge of the region (on none of their lines, to be simple).
    const EP2 c = ep2(centre);
    const auto& ci = CGAL::approx(c);
    for (std::size_t i = 0; i < receiver_curves; ++i) {
      const auto &p = CGAL::approx(curves[i].a), &q = CGAL::approx(curves[i].b);
      bool decided;
      {
        CGAL::Protect_FPU_rounding<true> upward;
        const IVU o = orient_iv(p, q, ci);
        decided = o.inf() > 0 || o.sup() < 0;
      }
      if (!decided && CGAL::orientation(curves[i].a, curves[i].b, c) == CGAL::COLLINEAR) return std::nullopt;
    }
  } else {  // the cover's bounds; the centroid of the ring's vertices (convex: strictly inside)
    b = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    for (const auto& p : r.cover_iv)
      for (int m = 0; m < 2; ++m) b[2 * m] = std::min(b[2 * m], p[m].inf()), b[2 * m + 1] = std::max(b[2 * m + 1], p[m].sup());
    centre = {0, 0};
    for (const auto& p : r.ring) centre[0] += p[0], centre[1] += p[1];
    centre[0] /= Q(long(r.ring.size())), centre[1] /= Q(long(r.ring.size()));
    for (const auto& p : r.ring) fence_iv.push_back({ivu(p[0]), ivu(p[1])});
  }
  const EP2 c = ep2(centre);
  int w = 0;
  for (const ShadowSet* s : sets) {
    const std::optional<int> ws = s->winding_at(c);
    if (!ws) return std::nullopt;
    w += *ws;
  }
  if (within) {  // the rectangle's sides as fence curves (exact doubles)
    const std::array<EP2, 4> corner{known_point(b[0], b[2]), known_point(b[1], b[2]), known_point(b[1], b[3]),
                                    known_point(b[0], b[3])};
    for (std::size_t k = 0; k < 4; ++k) curves.push_back({corner[k], corner[(k + 1) % 4], Winding{0, 0, 1}, std::nullopt, std::nullopt});
  }
  // The shadow curves trimmed to the box widened once more (their ends then stay clear of the
  // fence's edges): nothing inside the fence changes.
  const std::array<double, 4> trim = widened(b);
  std::size_t k = 0;
  CGAL::Protect_FPU_rounding<true> upward;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const WCurve& cv = curves[i];
    const bool shadow_only = cv.w.receiver == 0 && cv.w.fence == 0;
    const auto &p = CGAL::approx(cv.a), &q = CGAL::approx(cv.b);
    bool misses = shadow_only &&
                  ((p.x().sup() < b[0] && q.x().sup() < b[0]) || (p.x().inf() > b[1] && q.x().inf() > b[1]) ||
                   (p.y().sup() < b[2] && q.y().sup() < b[2]) || (p.y().inf() > b[3] && q.y().inf() > b[3]));
    // Or both ends certainly on the outer side of one edge line of the (convex) fence.
    for (std::size_t e = 0; e < fence_iv.size() && shadow_only && !misses; ++e) {
      const IV2 &u = fence_iv[e], &v = fence_iv[(e + 1) % fence_iv.size()];
      misses = orient_iv(u, v, p).sup() < 0 && orient_iv(u, v, q).sup() < 0;
    }
    if (misses) continue;
    if (k != i) curves[k] = std::move(curves[i]);
    if (shadow_only) trim_to_rectangle(curves[k], trim);
    ++k;
  }
  curves.resize(k);
  return WindingSeed{c, w};
}

bool ExactReference::Impl::split_receiver(const Receiver& r, const std::vector<const ShadowSet*>& sets,
                                          const std::shared_ptr<const PieceBox>& box, bool keep, Domain* vis,
                                          Domain* hid, const VisibleRegion* within, VisibleRegion* region) const {
  bool none = true;
  for (const ShadowSet* s : sets) {
    if (s->hides_all) {
      if (hid) append(*hid, r.whole);
      return false;
    }
    none = none && s->no_edges();
  }
  if (none) {
    if (vis) append(*vis, r.whole);
    return true;
  }
  std::vector<WCurve> curves;
  std::map<ShadowSet::Key, EP2> canon;  // one object per viewpoint-independent point across the sets
  // A receiver's own ring is also the fence of a seeded walk (below); an earlier region is not
  // (it need not be connected).
  // (inside on its left; on_line: a line it is known to lie on, WCurve::on_line)
  auto receiver_edge = [&](const EP2& a, const EP2& b, std::optional<std::pair<EP2, EP2>> on_line = std::nullopt) {
    curves.push_back({a, b, Winding{0, 1, within ? 0 : 1}, std::nullopt, std::move(on_line)});
  };
  if (within) {
    canon = within->canon;
    for (std::size_t k = 0; k < within->edges.size(); ++k) {
      const auto& e = within->edges[k];
      // (the lines the region's edges are known on, below; not on the plain path, which decides
      // every predicate exactly: tests/reference/filtered_exact_test.cpp compares the two)
      receiver_edge(e.first, e.second, r.filters ? std::optional<std::pair<EP2, EP2>>(within->lines[k]) : std::nullopt);
    }
  } else {
    // The scene triangle's vertices as the same objects as the shadows' points for them (canon:
    // an occluder that has the vertex in the receiver's plane, a neighbour sharing it), the ring's
    // own points among them: the arrangement sees one point, and a shadow edge along a shared
    // edge is the receiver's own edge, not a collinear copy whose every predicate with the ring is
    // degenerate. And a clipped ring's edge on a triangle edge with that edge's line, whose ends a
    // neighbour's shadow edge along it shares: the arrangement knows the two on one line, and the
    // ring's points on it, by construction (WindingContext's incidences), not by degenerate exact
    // predicates.
    std::array<const EP2*, 3> corner{};
    const Triangle& td = scene.triangles[r.t];
    const int fi = r.frame().i, fj = r.frame().j;
    for (int v = 0; v < 3; ++v) {
      const Vec3& P = td[std::size_t(v)];
      corner[std::size_t(v)] = &canon.emplace(ShadowSet::Key{P, P}, known_point(P[std::size_t(fi)], P[std::size_t(fj)])).first->second;
    }
    std::vector<EP2> ring;
    for (std::size_t k = 0; k < r.ring.size(); ++k) {
      const int v = r.ring_vertices[k];
      ring.push_back(v >= 0 ? *corner[std::size_t(v)] : ep2(r.ring[k]));
    }
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const int e = r.ring_lines.empty() || !r.filters ? -1 : r.ring_lines[k];  // (no line known on the plain path)
      if (e >= 0) receiver_edge(ring[k], ring[(k + 1) % ring.size()], std::make_pair(*corner[std::size_t(e)], *corner[std::size_t((e + 1) % 3)]));
      else receiver_edge(ring[k], ring[(k + 1) % ring.size()]);
    }
  }
  const std::size_t receiver_curves = curves.size();
  for (const ShadowSet* s : sets) s->curves(curves, canon);
  const std::optional<WindingSeed> seed = fence(r, sets, within, receiver_curves, curves);
  WindingFaces arr;
  winding_faces(curves, arr, seed);
  if (r.work) {
    ++r.work->arrangements;
    r.work->curves += arr.curves;
    r.work->edges += arr.edges;
  }
  WindingContext& pts = arr.points;
  // A face's ring without its collinear vertices (decided exactly; a dropped vertex that no
  // predicate needed exactly is never evaluated): its points' ids.
  auto ring_of = [&](const std::vector<int>& ids) {
    return simplify_ring(ids, [&](int a, int b, int c) { return pts.collinear(a, b, c); });
  };
  if (region) {
    region->valid = true;
    region->canon = std::move(canon);
  }
  bool visible = false;
  for (const WindingFace& f : arr.faces) {
    const Region g = f.region;
    visible = visible || g == Region::Visible;
    Domain* d = g == Region::Visible ? vis : g == Region::Hidden ? hid : nullptr;
    if (d) {
      // The rings as the points' enclosures (no rational: exact_piece.h's LazyRings), with the
      // points' objects, whose exact values the rationals are made of if a fallback asks.
      std::vector<std::vector<DDP2>> dd;
      std::vector<std::vector<EP2>> objects;
      auto add_ring = [&](const std::vector<int>& ids) {  // (a ring left empty adds nothing to an integral)
        const std::vector<int> kept = ring_of(ids);
        if (kept.empty()) return false;
        dd.emplace_back();
        objects.emplace_back();
        for (int i : kept) {
          dd.back().push_back(pts.enclosure(i));
          objects.back().push_back(pts.object(i));
        }
        return true;
      };
      // The fan of the integral starts at the first outer ring's first vertex: none, no piece.
      if (!f.outer.empty() && add_ring(f.outer[0])) {
        for (std::size_t k = 1; k < f.outer.size(); ++k) add_ring(f.outer[k]);
        for (const auto& c : f.holes) add_ring(c);
        auto exact = [objects = std::move(objects)] {
          LazyRings::Rings q(objects.size());
          for (std::size_t k = 0; k < objects.size(); ++k)
            for (const EP2& p : objects[k]) q[k].push_back(exact_of(p));
          return q;
        };
        auto geom = std::make_shared<const ExactPieceGeometry>(
            ExactPieceGeometry{r.plane, {}, std::make_shared<const LazyRings>(std::move(dd), std::move(exact))});
        integrate(geom, box, r.t, keep, *d, r.filters);
      }
    }
    if (region && g == Region::Visible) {  // the face lies on the left of each of its edges
      // Each edge with the line it is known on (WindingContext::line_of): the pieces of one receiver
      // or shadow edge stay known on one line in the ancestors' arrangements, where a neighbour's
      // shadow along the same edge shares it.
      auto add = [&](const std::vector<int>& ids, const std::vector<std::array<int, 2>>& lines) {
        for (std::size_t k = 0; k < ids.size(); ++k) {
          region->edges.emplace_back(pts.object(ids[k]), pts.object(ids[(k + 1) % ids.size()]));
          region->lines.emplace_back(pts.object(lines[k][0]), pts.object(lines[k][1]));
        }
      };
      for (std::size_t k = 0; k < f.outer.size(); ++k) add(f.outer[k], f.outer_lines[k]);
      for (std::size_t k = 0; k < f.holes.size(); ++k) add(f.holes[k], f.hole_lines[k]);
    }
  }
  return visible;
}

}  // namespace vkd
