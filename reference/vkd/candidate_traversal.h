// candidate_traversal.h: the AABB tree over the scene and its traversal by a convex polytope (occluder candidates).
// Internal to the exact reference: included by the engine's files (exact_engine.h) only.
#pragma once
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "vkd/exact_rational.h"

namespace vkd::exact_detail {

using TriIt = std::vector<IK::Triangle_3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<IK, TriIt>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<IK, Primitive>>;

// Whether a box b may meet the convex polytope (half-spaces f >= 0) inside the box `region`: it
// meets the region and no half-space certainly excludes it (upper_bound_on_box). A filter: false
// only when b certainly misses the polytope.
inline bool box_may_meet(const std::vector<const Halfspace*>& planes, const CGAL::Bbox_3& region, const CGAL::Bbox_3& b) {
  if (!CGAL::do_overlap(region, b)) return false;
  for (const Halfspace* h : planes)
    if (upper_bound_on_box(*h, b) < 0) return false;
  return true;
}

// upper_bound_on_box(h, b) for every box b inside g, at most: the same rounded sum at g's corner
// (round-to-nearest sums and products are monotone, and g's corner is at least b's along n~) and a
// magnitude with max(|g.min_m|, |g.max_m|) >= |b's corner_m|. So a negative value here means a
// negative upper_bound_on_box for every box inside g (the same decision, not a looser one).
inline double upper_bound_on_boxes_in(const Halfspace& h, const CGAL::Bbox_3& g) {
  double sum = 0, mag = 0;
  for (int m = 0; m < 3; ++m) {
    const double c = h.nd[m] >= 0 ? g.max(m) : g.min(m);
    sum += h.nd[m] * (c - h.od[m]);
    mag += std::fabs(h.nd[m]) * (std::max(std::fabs(g.min(m)), std::fabs(g.max(m))) + std::fabs(h.od[m]));
  }
  return sum + (16 * 0x1p-53 * mag + h.slack + 1e-300);
}

/// The candidates of a block of passes (sorted triangle ids, each once) and the boxes of
/// consecutive groups of them: groups[g] holds the boxes of ids[g kGroup, (g + 1) kGroup). A pass
/// filters the pool by box_may_meet; a group that certainly misses (the region, or one plane by
/// upper_bound_on_boxes_in) is skipped whole, which box_may_meet would have decided the same way
/// for each of its members: the kept ids are the same, in the same order.
struct CandidatePool {
  static constexpr std::size_t kGroup = 8;
  std::vector<std::size_t> ids;
  std::vector<CGAL::Bbox_3> groups;
  CandidatePool(std::vector<std::size_t> ids_, const std::vector<CGAL::Bbox_3>& boxes) : ids(std::move(ids_)) {
    groups.reserve((ids.size() + kGroup - 1) / kGroup);
    for (std::size_t g = 0; g < ids.size(); g += kGroup) {
      CGAL::Bbox_3 b = boxes[ids[g]];
      for (std::size_t i = g + 1; i < std::min(ids.size(), g + kGroup); ++i) b += boxes[ids[i]];
      groups.push_back(b);
    }
  }
  /// Appends to out the ids whose boxes (boxes[id]) may meet the polytope `planes` within `region`.
  /// The same arithmetic as box_may_meet and upper_bound_on_boxes_in, on a compact copy of the
  /// planes (the magnitudes |n~_m| and |o~_m| taken once: the same values), and a plane that
  /// excludes a box is tried first on the next boxes (a conjunction of pure tests: the order
  /// changes no decision, only how soon a miss is found).
  void filter(const std::vector<const Halfspace*>& planes, const CGAL::Bbox_3& region, const std::vector<CGAL::Bbox_3>& boxes,
              std::vector<std::size_t>& out) const {
    struct Plane {
      double nd[3], od[3], an[3], ao[3], slack;
      bool up[3];  // n~_m >= 0: the box's corner takes the max along m
    };
    Plane local[16];
    std::vector<Plane> heap;
    Plane* ps = local;
    if (planes.size() > 16) heap.resize(planes.size()), ps = heap.data();
    const std::size_t np = planes.size();
    for (std::size_t k = 0; k < np; ++k) {
      const Halfspace& h = *planes[k];
      for (int m = 0; m < 3; ++m) {
        ps[k].nd[m] = h.nd[m], ps[k].od[m] = h.od[m], ps[k].an[m] = std::fabs(h.nd[m]), ps[k].ao[m] = std::fabs(h.od[m]);
        ps[k].up[m] = h.nd[m] >= 0;
      }
      ps[k].slack = h.slack;
    }
    auto to_front = [&](std::size_t k) {
      if (k > 0) std::swap(ps[0], ps[k]);
    };
    // !box_may_meet(planes, region, b) for a member's box; for a group's box (whole), whether
    // upper_bound_on_boxes_in < 0 for some plane: the magnitude then takes max(|min_m|, |max_m|).
    auto misses = [&](const CGAL::Bbox_3& b, bool whole) {
      if (!CGAL::do_overlap(region, b)) return true;
      for (std::size_t k = 0; k < np; ++k) {
        const Plane& h = ps[k];
        double sum = 0, mag = 0;
        for (int m = 0; m < 3; ++m) {
          const double c = h.up[m] ? b.max(m) : b.min(m);
          sum += h.nd[m] * (c - h.od[m]);
          mag += h.an[m] * ((whole ? std::max(std::fabs(b.min(m)), std::fabs(b.max(m))) : std::fabs(c)) + h.ao[m]);
        }
        if (sum + (16 * 0x1p-53 * mag + h.slack + 1e-300) < 0) {
          to_front(k);
          return true;
        }
      }
      return false;
    };
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (misses(groups[g], true)) continue;
      for (std::size_t i = g * kGroup; i < std::min(ids.size(), (g + 1) * kGroup); ++i)
        if (!misses(boxes[ids[i]], false)) out.push_back(ids[i]);
    }
  }
};

// AABB-tree traversal that lists the primitives in nodes meeting a convex polytope (given by
// half-spaces f >= 0) and a bounding box: nodes certainly outside one half-space are pruned, and
// a primitive is listed when its own box may meet the polytope (box_may_meet).
struct PolytopeQuery {};
template <class PrimitiveT, class TriItT>
struct PolytopeTraversal {
  const std::vector<const Halfspace*>& planes;
  CGAL::Bbox_3 bbox;
  TriItT begin;
  std::vector<std::size_t>& out;
  bool go_further() const { return true; }
  void intersection(const PolytopeQuery&, const PrimitiveT& p) {
    if (box_may_meet(planes, bbox, p.datum().bbox())) out.push_back(std::size_t(p.id() - begin));
  }
  template <class Node>
  bool do_intersect(const PolytopeQuery&, const Node& node) const {
    return box_may_meet(planes, bbox, node.bbox());
  }
};

}  // namespace vkd::exact_detail
