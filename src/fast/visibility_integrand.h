// visibility_integrand.h: the integrand of the visible-domain factors at one surface point:
// K(H^-1 (p - x)) times point-to-point visibility from y (observer) and from y and a_j (ancestors).
#pragma once
#include <cstddef>
#include <optional>
#include <vector>

#include "fast/embree_scene.h"
#include "fast/surface_sampler.h"
#include "vkd/closed_form.h"

namespace vkd::fast {

/// Factor f = 0 is `full` (visibility 1), f = 1 `observer` (V_y), f = 1 + j ancestor j (V_y V_aj).
/// A point on a piece whose plane contains the viewpoint is seen edge-on: visibility 0 (as in the
/// reference). Visibility rays exclude the point's own triangle by primitive id.
class VisibilityIntegrand {
 public:
  /// `pieces` from clipped_pieces(triangles, k, x); y absent: only f = 0.
  VisibilityIntegrand(const EmbreeScene& rays, const std::vector<Triangle>& triangles,
                      const std::vector<ClippedPiece>& pieces, const KernelBox& k, const Vec3& x,
                      const std::optional<Vec3>& y, const std::vector<Vec3>& ancestors);
  /// Number of factors M: 1 without observer, else 2 + number of ancestors.
  std::size_t factors() const { return m_; }
  /// Values at one point, width() doubles: out[f] = K V_f, out[M + f] = V_f, out[2M + f] = K E_f
  /// where E_f = 1 unless the point's piece is seen edge-on from y (or a_j): K in units of 1.
  std::size_t width() const { return 3 * m_; }
  /// `active` (one flag per ancestor, or null for all): an inactive ancestor's columns are 0 and
  /// it casts no ray.
  void eval(const SurfacePoint& s, double* out, const unsigned char* active = nullptr) const;
  /// Closed-form sum of the factors of the pieces not seen edge-on for factor f (the control
  /// variate of mc-cv: the factor as if nothing occluded).
  double unoccluded(std::size_t f) const { return unoccluded_[f]; }
  /// Whether piece `piece` is seen edge-on from view v (0: y, 1 + j: a_j): v lies in the plane of
  /// its scene triangle, the test that zeroes E_f in eval().
  bool edge_on(std::size_t piece, std::size_t v) const { return edge_on_[piece * views_.size() + v] != 0; }

 private:
  const EmbreeScene& rays_;
  const std::vector<Triangle>& tris_;
  const std::vector<ClippedPiece>& pieces_;
  KernelBox k_;
  Vec3 x_;
  std::vector<Vec3> views_;            // y, a_0, a_1, ...
  std::vector<unsigned char> edge_on_; // [piece * views + view]
  std::vector<double> unoccluded_;
  std::size_t m_ = 1;
};

}  // namespace vkd::fast
