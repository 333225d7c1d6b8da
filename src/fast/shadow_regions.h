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
#include "vkd/piece_finish.h"

namespace vkd::fast {
class TriangleBvh;
}

namespace vkd::fast {

/// The shadows on one piece: convex polygons in its plane (local coordinates p - x, scene units)
/// and the view casting each, or `whole` when they are not computed (too much work or not
/// certain: the piece is then sampled as a whole).
struct PieceShadows {
  bool whole = false;
  std::vector<std::vector<Vec3>> rings;
  std::vector<std::uint32_t> view;
};

/// Limits and tolerances of piece_shadows (the defaults are mc-cv's).
struct ShadowOptions {
  const TriangleBvh* bvh = nullptr;  ///< given: candidates from its traversal, no candidate budget
  std::size_t budget = 4096;      ///< at most this many candidates per view (Embree's box query)
  std::size_t max_pairs = 32768;  ///< and at most max_pairs / (number of pieces)
  std::size_t max_per_piece = 256;
  /// > 0: an occluder whose three vertices lie within coplanar_tol (|q| + |p0|) of the piece's
  /// plane (local coordinates, p0 a vertex of the piece) is taken as coplanar and casts nothing
  /// (the exact reference's rule for coplanar occluders, with rounding); 0: only the sign decides.
  double coplanar_tol = 0;
  /// A piece whose pyramid has fewer than 3 side planes in double (a sliver of no area seen from
  /// v) gets no shadow (true) or goes whole when a shadow reaches v's level (false, mc-cv).
  bool degenerate_unshadowed = false;
  /// Pruning that casts the same shadows: candidates go through the shadow test in groups of eight
  /// whose joint box is tested first (a group that certainly casts nothing, by a bound with a
  /// rounding allowance, is skipped whole), and with opt.bvh a block of one piece is traversed by
  /// its own pyramid too. false: every candidate of the hull over the block's box tested alone
  /// (the path the tests compare with).
  bool prune = true;
};

/// The shadows cast on each piece from each of `views` (views[0] the observer, then the
/// ancestors). Ancestors cast nothing on a piece seen edge-on from views[0] (no factor holds area
/// there), and no view casts on a piece it sees edge-on (the integrand's test: v in the plane of
/// the piece's scene triangle).
///
/// Candidates: with opt.bvh, the triangles of the view's shadow volume conv(v, B(x)) (no budget);
/// without, Embree's box query around conv(v, B(x)), and a piece is `whole` when a view has more
/// than `budget` candidates or more than `max_pairs` / (number of pieces) (the work is pieces x
/// candidates; the candidate search stops there). A piece is also `whole` when an occluder reaches
/// within 1e-9 (relative) of v's level above the piece's plane (a shadow projected from near the
/// apex), or when it collects more than `max_per_piece` shadows.
///
/// Candidates are rejected by bounding box, by lying on or behind the piece's plane (seen from v),
/// by v lying in their plane (they never block), by lying outside a side plane of the pyramid;
/// the others are clipped (Sutherland-Hodgman) to the front half-space and the side planes and
/// projected. \warning double precision: a shadow boundary is within rounding of the exact one, and
/// an occluder within rounding of the piece's plane may be dropped (its true shadow is a sliver).
std::vector<PieceShadows> piece_shadows(const FastScene& s, const std::vector<ClippedPiece>& pieces, const KernelBox& k,
                                        const Vec3& x, const std::vector<Vec3>& views, const ShadowOptions& opt = {});

/// piece_shadows' work for views[w] alone, added to `per` (one entry per piece, labels w; a piece
/// made `whole` keeps its rings until drop_whole_rings, as piece_shadows ends), leaving out the
/// pieces marked in `skip` (empty: none).
void add_view_shadows(const FastScene& s, const std::vector<ClippedPiece>& pieces, const KernelBox& k, const Vec3& x,
                      const std::vector<Vec3>& views, std::size_t w, const std::vector<char>& skip, const ShadowOptions& opt,
                      std::vector<PieceShadows>& per);
/// Clears the rings and views of the pieces made `whole` (they are sampled or taken as a whole).
void drop_whole_rings(std::vector<PieceShadows>& per);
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
/// the rest first). `stop_at_view0`: a fragment covered by a shadow of view 0 (the observer: it is
/// then hidden for every factor) is not split further, and its label holds 0 and the views of
/// the shadows before; nor is a sliver (is_sliver: float-split takes it as hidden from every
/// view, whatever its label), and the overlay ends when every fragment is one or the other
/// (float-split's use). Fragments are in no particular order. `first` > 0: `out` holds the overlay
/// of the rings before it (the same piece, the same stop_at_view0), which goes on from there.
/// `all_closed` (given): set to whether stop_at_view0 left every fragment closed.
/// \warning double precision: fragments meet within rounding (slivers of that width may be lost
/// or labelled as their neighbour).
bool shadow_overlay(const ClippedPiece& piece, const PieceShadows& sh, std::vector<ShadowFragment>& out,
                    std::size_t budget = 2048, std::size_t max_splits = 65536, bool stop_at_view0 = false,
                    std::size_t first = 0, bool* all_closed = nullptr);

/// The larger side of a ring's bounding box (scene units).
double extent(const std::vector<Pt2<double>>& r);
/// Whether a fragment `ring` of a piece (twice its area piece_area2, its extent piece_extent) is a
/// sliver: below 1e-13 of the piece's area, or thinner than 1e-10 of the piece's extent (twice its
/// area below 1e-10 piece_extent times its own extent): a gap of rounding width between adjacent
/// shadows, not a visible part (float-split's rule).
bool is_sliver(const std::vector<Pt2<double>>& ring, double piece_area2, double piece_extent);
/// The closed form (factor, area) of a convex fragment `ring` of piece P (its frame's projection
/// coordinates, counter-clockwise): the fast closed form (closed_form_fast.h, proved to 2^-44
/// relative, also near the box's faces where K is tiny) on each fan triangle, lifted to local
/// coordinates (x = 0 then); the plain double ring integral where that does not answer.
/// \warning double precision, one square root (the area element).
PieceValues<double> fragment_closed_form(const ClippedPiece& P, const std::vector<Pt2<double>>& ring, const KernelBox& k);

}  // namespace vkd::fast
