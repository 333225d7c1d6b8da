// occlusion_cull.h: which clipped pieces could be occluded at all from a viewpoint (conservative),
// so that mc-cv samples only the part of the box where occlusion is possible.
#pragma once
#include "fast/estimator.h"

namespace vkd::fast {

/// False when no scene triangle can cross a segment from v to the piece (box centre x, piece in
/// coordinates local to x): every triangle near the pyramid conv(v, piece) (BVH candidates) is
/// the piece's own triangle, has v in its plane, lies on or behind the piece's plane (seen from
/// v), or lies outside one of the pyramid's side planes. True otherwise (it may occlude).
/// Double precision; a triangle is culled only when it is outside by more than 1e-12 of the
/// scale of the test (relative). A piece seen edge-on (v in its plane) returns true: it holds
/// no visible area, and sampling it keeps the area estimates right (its residual is 0).
/// Rounding errs towards "may be occluded", except for
/// triangles within that relative distance above the piece's plane (their shadow is a sliver).
/// `candidates`: triangles near conv(v, B(x)) (ascending), shared by the pieces of one box.
bool may_be_occluded(const FastScene& s, const ClippedPiece& piece, const Vec3& x, const Vec3& v,
                     const std::vector<std::size_t>& candidates);

/// For each piece, whether it may be occluded from v (the test above), the candidates gathered
/// once around conv(v, B(x)). Work is bounded: when there are more than `budget` candidates
/// the culling is skipped and every piece counts as possibly occluded (still unbiased).
std::vector<unsigned char> may_be_occluded_all(const FastScene& s, const std::vector<ClippedPiece>& pieces,
                                               const KernelBox& k, const Vec3& x, const Vec3& v,
                                               std::size_t budget = 4096);

}  // namespace vkd::fast
