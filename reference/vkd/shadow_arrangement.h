// shadow_arrangement.h: shadows on a receiver (oriented edges, shared edges cancelled) and the visible region an arrangement of them leaves (winding_arrangement.h builds it).
// Internal to the exact reference: included by the engine's files (exact_engine.h) only.
#pragma once
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "vkd/exact_rational.h"
#include "vkd/recipe_point.h"       // known_point
#include "vkd/winding_arrangement.h"  // the arrangement of the surviving edges

namespace vkd::exact_detail {

// --- shadows on a receiver -------------------------------------------------------------------
// What one viewpoint casts on one receiver: the oriented boundary edges of its shadows (each
// shadow a convex polygon, counter-clockwise; an edge shared by two adjacent shadows in opposite
// directions is cancelled before anything is built, since it changes no winding number).
struct ShadowSet {
  bool hides_all = false;  // the viewpoint sees none of the receiver (in its plane, or one shadow covers it)
  bool any = false;        // some occluder casts a shadow of positive area on the receiver's cover
  // Candidates passed over unprojected because their shadows certainly miss what matters (the
  // pass's `within`): whether they cast on the cover (and so `any`) is not known.
  std::vector<std::size_t> dropped;
  // Projected vertices. A point that does not depend on the viewpoint (an occluder vertex in the
  // receiver plane, or the cut of an occluder edge by that plane) carries its key (the vertex
  // twice, or the edge's ends sorted), so that the arrangement of several sets uses one object
  // for it; projections of other vertices are the viewpoint's own.
  using Key = std::pair<Vec3, Vec3>;
  std::vector<EP2> points;
  std::vector<std::optional<Key>> keys;
  std::map<QP2, int> by_value;  // points computed eagerly (clipped by the pyramid), by exact value
  int point(EP2 p, std::optional<Key> key = std::nullopt) {
    points.push_back(std::move(p));
    keys.push_back(std::move(key));
    return int(points.size()) - 1;
  }
  int exact_point(const QP2& p, std::optional<Key> key = std::nullopt) {  // (key: as point()'s, for the first of the value)
    auto it = by_value.find(p);
    if (it != by_value.end()) return it->second;
    const int id = point(known_point(p), std::move(key));
    by_value.emplace(p, id);
    return id;
  }
  std::map<std::pair<int, int>, int> net;           // (a < b) -> number of edges a->b minus edges b->a
  bool no_edges() const {
    for (const auto& e : net)
      if (e.second != 0) return false;
    return true;
  }
  std::vector<std::vector<int>> rings;  // the shadows added, as counter-clockwise rings of point ids
  void add_ring(const std::vector<int>& ring) {
    rings.push_back(ring);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      int a = ring[k], b = ring[(k + 1) % ring.size()];
      if (a == b) continue;
      if (a < b) ++net[{a, b}];
      else --net[{b, a}];
    }
  }
  // The number of the shadows added that hold the point c strictly inside, or nullopt when c
  // lies on the boundary of one: each side decided on intervals, and exactly where they do not.
  std::optional<int> winding_at(const EP2& c) const {
    const auto& ci = CGAL::approx(c);
    int count = 0;
    for (const std::vector<int>& ring : rings) {
      bool out = false;
      std::vector<std::size_t> undecided;
      {
        CGAL::Protect_FPU_rounding<true> upward;
        for (std::size_t k = 0; k < ring.size() && !out; ++k) {
          const auto& a = CGAL::approx(points[std::size_t(ring[k])]);
          const auto& b = CGAL::approx(points[std::size_t(ring[(k + 1) % ring.size()])]);
          const IVU o = orient_iv(a, b, ci);
          if (o.sup() < 0) out = true;
          else if (!(o.inf() > 0)) undecided.push_back(k);
        }
      }
      if (out) continue;
      bool on = false;
      for (std::size_t k : undecided) {
        const CGAL::Orientation o =
            CGAL::orientation(points[std::size_t(ring[k])], points[std::size_t(ring[(k + 1) % ring.size()])], c);
        if (o == CGAL::NEGATIVE) {
          out = true;
          break;
        }
        on = on || o == CGAL::COLLINEAR;
      }
      if (out) continue;
      if (on) return std::nullopt;
      ++count;
    }
    return count;
  }
  // The surviving edges as arrangement curves, with their shadow winding increments; `canon`
  // maps each exact point to one object across the sets of an arrangement.
  void curves(std::vector<WCurve>& out, std::map<Key, EP2>& canon) const {
    auto obj = [&](int i) -> const EP2& {
      const auto& k = keys[std::size_t(i)];
      return k ? canon.emplace(*k, points[std::size_t(i)]).first->second : points[std::size_t(i)];
    };
    for (const auto& e : net) {
      if (e.second == 0) continue;
      const EP2 &a = obj(e.first.first), &b = obj(e.first.second);
      out.push_back({a, b, Winding{e.second, 0}, std::nullopt, std::nullopt});  // e.second edges a->b, interior on their left
    }
  }
};

inline EP2 ep2(const QP2& p) { return known_point(p); }

// The visible region of a receiver as one arrangement left it, for the next viewpoint (an
// ancestor: V(y, x, a) is what a's shadows leave of it): the boundary edges of its visible faces,
// each with the visible side on its left, and the viewpoint-independent points by key.
struct VisibleRegion {
  bool valid = false;
  std::vector<std::pair<EP2, EP2>> edges;
  std::vector<std::pair<EP2, EP2>> lines;  // per edge: two points of the line it is known on (WindingContext::line_of)
  std::map<std::pair<Vec3, Vec3>, EP2> canon;
};

// Sign of the orientation of c relative to the directed line a->b.
inline int orient(const EP2& a, const EP2& b, const EP2& c) { return int(CGAL::orientation(a, b, c)); }

// True when some edge line of the convex counter-clockwise polygon A has every point of B on its
// closed outer side; `outside(a, b, p)` says p is on that side of the directed line a->b (for
// exact points exactly, for intervals certainly).
template <class P, class Outside>
bool edge_separates(const std::vector<P>& A, const std::vector<P>& B, const Outside& outside) {
  for (std::size_t e = 0; e < A.size(); ++e) {
    bool all_out = true;
    for (const P& p : B)
      if (!outside(A[e], A[(e + 1) % A.size()], p)) {
        all_out = false;
        break;
      }
    if (all_out) return true;
  }
  return false;
}

// A point as an interval pair (IVU: only inside a CGAL::Protect_FPU_rounding<true> scope).
using IV2 = std::array<IVU, 2>;

// overlap_with_area (below) on interval points that hold the exact ones: its exact answer when
// every orientation it depends on is certain, else nullopt. Only inside an upward-rounding scope.
inline std::optional<bool> overlap_with_area_iv(const std::vector<IV2>& P, const std::vector<IV2>& C) {
  // Some edge line of A has all of B on its closed outer side: true, false, or unknown.
  auto separates = [](const std::vector<IV2>& A, const std::vector<IV2>& B) -> std::optional<bool> {
    bool unknown = false;
    for (std::size_t e = 0; e < A.size(); ++e) {
      const IV2 &a = A[e], &b = A[(e + 1) % A.size()];
      int state = 1;  // 1: every point certainly out, 0: some point certainly in, 2: unknown
      for (const IV2& p : B) {
        const IVU o = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        if (o.inf() > 0) {
          state = 0;
          break;
        }
        if (!(o.sup() <= 0)) state = 2;
      }
      if (state == 1) return true;
      if (state == 2) unknown = true;
    }
    if (unknown) return std::nullopt;
    return false;
  };
  const std::optional<bool> s1 = separates(P, C);
  if (s1 == std::optional<bool>(true)) return false;
  const std::optional<bool> s2 = separates(C, P);
  if (s2 == std::optional<bool>(true)) return false;
  if (s1 && s2) return true;
  return std::nullopt;
}

// True when the convex counter-clockwise polygons P and C overlap with positive area: no edge line
// of either one has the other entirely on its closed outer side.
inline bool overlap_with_area(const std::vector<EP2>& P, const std::vector<EP2>& C) {
  auto outside = [](const EP2& a, const EP2& b, const EP2& p) { return orient(a, b, p) <= 0; };
  return !edge_separates(P, C, outside) && !edge_separates(C, P, outside);
}

// overlap_with_area, the same answer, with each edge's orientations on the points' intervals
// first: an edge that some point certainly enters separates nothing, and only the points that the
// intervals leave undecided are oriented exactly (a shadow edge through a cover vertex, say, where
// the exact loop above may evaluate lazy points before it meets a point certainly inside).
// Outside any rounding scope (it opens its own).
inline bool overlap_with_area_filtered(const std::vector<EP2>& P, const std::vector<EP2>& C) {
  auto separates = [](const std::vector<EP2>& A, const std::vector<EP2>& B) {
    std::vector<char> undecided(B.size());
    for (std::size_t e = 0; e < A.size(); ++e) {
      const EP2 &a = A[e], &b = A[(e + 1) % A.size()];
      int state = 1;  // 1: every point certainly out, 0: some point certainly in, 2: some undecided
      {
        CGAL::Protect_FPU_rounding<true> upward;
        for (std::size_t k = 0; k < B.size(); ++k) {
          const IVU o = orient_iv(CGAL::approx(a), CGAL::approx(b), CGAL::approx(B[k]));
          undecided[k] = !(o.inf() > 0 || o.sup() <= 0);
          if (o.inf() > 0) {
            state = 0;
            break;
          }
          if (undecided[k]) state = 2;
        }
      }
      if (state == 0) continue;
      bool all_out = true;
      for (std::size_t k = 0; k < B.size() && all_out && state == 2; ++k)
        if (undecided[k] && orient(a, b, B[k]) > 0) all_out = false;
      if (all_out) return true;
    }
    return false;
  };
  return !separates(P, C) && !separates(C, P);
}

}  // namespace vkd::exact_detail
