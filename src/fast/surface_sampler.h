// surface_sampler.h: uniform points on the clipped surfaces in B(x) (pdf 1/A, A their total area).
#pragma once
#include <cstddef>
#include <vector>

#include "vkd/closed_form.h"

namespace vkd::fast {

/// A point on the clipped surfaces: local coordinates (p - x, scene units) and its piece.
struct SurfacePoint {
  Vec3 local{0, 0, 0};
  std::size_t piece = 0;  ///< index into the pieces the sampler was built from
};

/// Fan-triangulates the clipped pieces and maps the unit square onto their union, preserving
/// measure: u1 picks a fan triangle by its area (inverse CDF) and is then rescaled to [0, 1)
/// within that triangle's interval; (u1', u2) gives the point by the square-root warp
/// (1 - sqrt(u1')) A + sqrt(u1') ((1 - u2) B + u2 C). Uniform (u1, u2) give uniform points; the
/// map is what randomized QMC point sets are fed through as well.
class SurfaceSampler {
 public:
  explicit SurfaceSampler(const std::vector<ClippedPiece>& pieces);
  /// Total area A of the pieces (scene units squared); 0 when the box holds no surface.
  double area() const { return total_; }
  SurfacePoint map(double u1, double u2) const;

 private:
  struct Fan {
    Vec3 a, b, c;
    std::size_t piece;
  };
  std::vector<Fan> fans_;
  std::vector<double> cdf_;  // cumulative area at the end of each fan triangle
  double total_ = 0;
  // Guide table of the inverse CDF (the cutpoint method): guide_[j] is the first fan whose
  // cdf exceeds j total / G, G = guide_.size(); map() starts its search there and walks to the
  // exact upper_bound, so the fan picked is the same as by binary search, in O(1) expected.
  std::vector<std::size_t> guide_;
};

}  // namespace vkd::fast
