// triangle_bvh.h: a bounding-volume hierarchy over a scene's triangles in double precision, for
// listing the occluder candidates of a convex polytope (a viewpoint's shadow volume over B(x)).
// Embree's queries are rays and balls; a ball around conv(v, B(x)) for a far viewpoint v holds
// tens of thousands of triangles, the polytope a few hundred. No Embree, no CGAL here.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vkd/geometry.h"

namespace vkd::fast {

/// A closed half-space n . p + d >= 0 (n of any length, scene units).
struct HalfSpace {
  Vec3 n{0, 0, 0};
  double d = 0;
};

/// The hull conv({v} U box lo..hi) as half-spaces: the box faces whose plane does not separate v
/// from the box, and the planes through v and each box edge that have the whole box on one side
/// (the silhouette). v inside the box: the box's six faces.
std::vector<HalfSpace> view_hull(const Vec3& v, const Vec3& lo, const Vec3& hi);

class TriangleBvh {
 public:
  /// Built once (binary, median split on the longest axis of the centroids, leaves of <= 4).
  explicit TriangleBvh(const std::vector<Triangle>& triangles);

  /// Indices (ascending) of a superset of the triangles meeting the polytope `planes` within the
  /// box lo..hi: nodes and triangles are rejected only when their bounding box lies outside the
  /// box or outside one plane by more than a rounding margin (1e-9 relative), so a triangle that
  /// meets the polytope is never left out.
  std::vector<std::size_t> in_polytope(const std::vector<HalfSpace>& planes, const Vec3& lo, const Vec3& hi) const;

 private:
  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0, count = 0;  ///< leaf: triangles order_[first, first + count); inner: count 0, children first, first + 1
  };
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
  std::vector<Vec3> tlo_, thi_;  ///< per triangle (scene order)
};

}  // namespace vkd::fast
