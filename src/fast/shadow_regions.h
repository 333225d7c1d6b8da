// shadow_regions.h: where the shadows of occluders fall on the clipped pieces of B(x), seen from
// viewpoints, in double precision: for each candidate occluder T and piece R (not seen edge-on),
// the central projection from v onto R's plane of T clipped to the pyramid conv(v, R); then their
// overlay per piece, as disjoint convex fragments labelled by the views that cannot see them.
// mc-cv integrates the fragments in closed form and checks them with rays.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fast/estimator.h"

namespace vkd::fast {

/// The shadows on one piece: convex polygons in its plane (local coordinates p - x, scene units)
/// and the view casting each, or `whole` when they are not computed (too much work or not
/// certain: the piece is then sampled as a whole).
struct PieceShadows {
  bool whole = false;
  std::vector<std::vector<Vec3>> rings;
  std::vector<std::uint32_t> view;
};

/// The shadows cast on each piece from each of `views` (views[0] the observer, then the
/// ancestors). Ancestors cast nothing on a piece seen edge-on from views[0] (no factor holds area
/// there), and no view casts on a piece it sees edge-on (the integrand's test: v in the plane of
/// the piece's scene triangle). A piece is `whole` when a view has more than `budget` candidate
/// triangles near conv(v, B(x)), or more than `max_pairs` / (number of pieces) (the work is
/// pieces x candidates; the candidate search stops there), when an occluder reaches within 1e-9 (relative) of v's level
/// above the piece's plane (a shadow projected from near the apex), or when it collects more than
/// `max_per_piece` shadows.
///
/// Candidates are rejected by bounding box, by lying on or behind the piece's plane (seen from v),
/// by v lying in their plane (they never block), by lying outside a side plane of the pyramid;
/// the others are clipped (Sutherland-Hodgman) to the front half-space and the side planes and
/// projected. \warning double precision: a shadow boundary is within rounding of the exact one, and
/// an occluder within rounding of the piece's plane may be dropped (its true shadow is a sliver).
std::vector<PieceShadows> piece_shadows(const FastScene& s, const std::vector<ClippedPiece>& pieces, const KernelBox& k,
                                        const Vec3& x, const std::vector<Vec3>& views, std::size_t budget = 4096,
                                        std::size_t max_pairs = 32768, std::size_t max_per_piece = 256);

/// A convex fragment of a piece (projection coordinates of the piece's frame, counter-clockwise)
/// and the views (ascending) whose shadows cover it (none: seen from every view).
struct ShadowFragment {
  std::vector<Pt2<double>> ring;
  std::vector<std::uint32_t> views;
};

/// The overlay of a piece's shadows: the piece cut into disjoint convex fragments along the
/// shadows' edges, each labelled by the views whose shadows contain it. Each shadow is first
/// clipped to the piece. False (out left partial) when more than `budget` fragments would be
/// needed, or more than `max_splits` fragment-by-shadow splits (the work: bounding boxes reject
/// the rest first). \warning double precision: fragments meet within rounding (slivers of that width
/// may be lost or labelled as their neighbour).
bool shadow_overlay(const ClippedPiece& piece, const PieceShadows& sh, std::vector<ShadowFragment>& out,
                    std::size_t budget = 2048, std::size_t max_splits = 65536);

}  // namespace vkd::fast
