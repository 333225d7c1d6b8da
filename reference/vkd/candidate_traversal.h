// candidate_traversal.h: the AABB tree over the scene and its traversal by a convex polytope (occluder candidates).
// Internal to the exact reference: included by the engine's files (exact_engine.h) only.
#pragma once
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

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
