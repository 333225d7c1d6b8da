// candidate_traversal.h: the AABB tree over the scene and its traversal by a convex polytope (occluder candidates).
// Internal to the exact reference: included by reference/vkd/exact_domains.cpp only (one CGAL
// translation unit).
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

// AABB-tree traversal that lists the primitives in nodes meeting a convex polytope (given by
// half-spaces f >= 0) and a bounding box: nodes certainly outside one half-space are pruned.
struct PolytopeQuery {};
template <class PrimitiveT, class TriItT>
struct PolytopeTraversal {
  const std::vector<const Halfspace*>& planes;
  CGAL::Bbox_3 bbox;
  TriItT begin;
  std::vector<std::size_t>& out;
  bool go_further() const { return true; }
  void intersection(const PolytopeQuery&, const PrimitiveT& p) {
    if (!CGAL::do_overlap(bbox, p.datum().bbox())) return;
    for (const Halfspace* h : planes)
      if (upper_bound_on_box(*h, p.datum().bbox()) < 0) return;
    out.push_back(std::size_t(p.id() - begin));
  }
  template <class Node>
  bool do_intersect(const PolytopeQuery&, const Node& node) const {
    if (!CGAL::do_overlap(bbox, node.bbox())) return false;
    for (const Halfspace* h : planes)
      if (upper_bound_on_box(*h, node.bbox()) < 0) return false;
    return true;
  }
};

}  // namespace vkd::exact_detail
