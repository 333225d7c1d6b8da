// embree_scene.h: the one wrapper around Embree 3 (device, scene, error callback). No other file
// calls rtc*. Visibility queries between points of a triangle soup, by occlusion rays.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "vkd/geometry.h"

namespace vkd::fast {

/// An Embree BVH over a scene's triangles (float, shifted by the scene's bounding-box centre so
/// that scenes far from the origin keep float precision), plus the double triangles for the
/// filter. Thread-safe for queries once constructed. Throws std::runtime_error on an Embree error.
class EmbreeScene {
 public:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  /// `triangles` in scene units; they are copied (the scene may go away).
  explicit EmbreeScene(const std::vector<Triangle>& triangles);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Point-to-point visibility with vkd's contract: true when the open segment (v, p) crosses no
  /// triangle strictly, triangle `exclude` (the sample's own triangle, by index) aside. Triangles
  /// whose plane contains v or p, and coplanar ones, never block.
  ///
  /// How: Embree (float) only proposes candidates along the segment widened by kWiden of its
  /// length at both ends (tnear = 0 at v - kWiden (p - v), tfar = 1 + 2 kWiden), and an occlusion
  /// filter callback decides each candidate: it rejects `exclude` by primitive id and any triangle
  /// that the segment does not cross strictly, by the reference's orientation tests evaluated in
  /// double on the input coordinates. The widening only enlarges the candidate set, it decides
  /// nothing. What remains approximate: double (not exact) orientation signs within rounding of
  /// a degenerate configuration, and Embree's float traversal, which can miss a candidate whose
  /// crossing lies within float rounding (~1e-7 relative) of the triangle's edges.
  bool visible(const Vec3& v, const Vec3& p, std::size_t exclude = kNone) const;

  /// Raw rtcOccluded1 on the same ray as visible() but with no filter at all (benchmarks only:
  /// the own triangle and touching triangles then count as hits).
  bool occluded_raw(const Vec3& v, const Vec3& p) const;

  /// Indices (ascending) of a superset of the triangles meeting the box lo..hi: Embree point
  /// query on a ball around the box, enlarged for float rounding; callers reject exactly after.
  /// When more than `max_count` are found the search stops and the result is max_count + 1
  /// entries kNone (a count, not indices: "too many").
  std::vector<std::size_t> triangles_near_box(const Vec3& lo, const Vec3& hi,
                                              std::size_t max_count = std::numeric_limits<std::size_t>::max()) const;
  /// The triangles of triangles_near_box(lo, hi) whose bounding box (double) meets the box
  /// enlarged by the query's float margin: still a superset of the triangles meeting the box,
  /// and about the set of them (the ball around a box holds ~2.7 times its volume); `max_count`
  /// as above.
  std::vector<std::size_t> box_candidates(const Vec3& lo, const Vec3& hi,
                                          std::size_t max_count = std::numeric_limits<std::size_t>::max()) const;
  /// A closest hit: the ray parameter t (direction as given, not normalized), the triangle and the
  /// hit point recomputed in double on the double triangle's plane (Embree's float t only picks
  /// the triangle).
  struct Hit {
    double t = 0;
    std::size_t tri = kNone;
    Vec3 p{};
  };
  /// Closest hit of the ray o + t d, t in (tnear, inf), triangle `exclude` (the origin's own
  /// triangle, by index) never hit. tri == kNone when the ray escapes.
  Hit intersect(const Vec3& o, const Vec3& d, std::size_t exclude = kNone, double tnear = 0) const;

  std::size_t size() const;
  static constexpr double kWiden = 1e-4;

 private:
  std::vector<std::size_t> near_box(const Vec3& lo, const Vec3& hi, bool bbox_test, std::size_t max_count) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkd::fast
