// stage_skips.h: `--stages auto`, the provable skips. A stage's work is skipped at a pixel only
// where it provably cannot change the result, so the image equals the full stage's bit for bit:
//  * empty box: no photon in the closed box B(x) -> every stage is exactly 0 (no visibility, no factor);
//  * VO with a free view: every triangle whose bounding box meets the bounding box of B(x) and y
//    lies in x's (axis-aligned) plane -> every photon in B(x) is seen from y, VO = none;
//  * NA with a free ancestor region: the same test for B(x) and the ancestor a (a strictly off the
//    plane; triangles whose axis-aligned plane contains a aside, as they never block from a) -> D(a, x) is all of the clipped surface, V(y, x, a) = D(y, x), so F(V) is F(D)'s value,
//    which an exact normalizer rounds to the same double (reused instead of computed).
// The tests are conservative: a tilted x triangle never qualifies.
#pragma once
#include <atomic>
#include <vector>

#include "estimate/normalizer.h"
#include "vkd/geometry.h"

namespace vkd::render {

/// True when every triangle whose bounding box meets the closed box [lo, hi] lies exactly in the
/// axis-aligned plane of triangle `tri` (false when `tri` is not axis-aligned), triangles whose
/// axis-aligned plane contains the viewpoint `v` and whose bounding box misses the kernel box
/// [blo, bhi] aside (they never block from v, and are no receivers).
bool only_coplanar_in(const std::vector<Triangle>& tris, std::size_t tri, const Vec3& lo, const Vec3& hi, const Vec3& v,
                      const Vec3& blo, const Vec3& bhi);

/// True when a triangle not in x's plane (within 1e-9 of the scene's size) has a bounding box
/// meeting [lo, hi]: the "near occluding walls" mask of the error report (not used for skips).
bool near_other_surface(const std::vector<Triangle>& tris, std::size_t tri, const Vec3& lo, const Vec3& hi);

/// A normalizer that reuses F(D(y, x)) for the ancestors whose region is free (see above) and asks
/// `base` only for the others. Counts reused and total ancestor factors.
class ReuseNormalizer : public Normalizer {
 public:
  ReuseNormalizer(const Normalizer& base, const std::vector<Triangle>& tris) : base_(base), tris_(tris) {}
  Factors factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                  bool need_observer, const std::vector<Vec3>& ancestors,
                  const std::vector<double>& weights = {}) const override;
  const char* name() const override { return base_.name(); }
  mutable std::atomic<long> reused{0}, total{0};

 private:
  const Normalizer& base_;
  const std::vector<Triangle>& tris_;
};

}  // namespace vkd::render
