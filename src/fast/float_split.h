// float_split.h: the `float-split` method: visibility by polygon splitting in double precision,
// the way the exact reference computes it (every occluder's shadow on every clipped piece, the
// pieces cut along the shadows, the visible parts integrated in closed form), with no exact
// fallback: what a careful floating-point implementation achieves. Deterministic; its failures
// are counted, never hidden.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "fast/estimator.h"

namespace vkd::fast {

/// The factors of one query, with the failures seen (kinds: "apex: ...", "exception: ...",
/// "nan", "negative", "observer > full", "ancestor > observer"). stderr is 0 (deterministic).
///
/// How: box_pieces (the scene clipped to B(x) in double-double, each piece's closed form: `full`);
/// for each view (observer, ancestors) the candidates of its shadow volume conv(v, B(x)) from a
/// double BVH (s.bvh, or one built for the call), every candidate's shadow on every piece
/// (shadow_regions.h: piece_shadows with no budget; occluders coplanar with a piece within
/// 1e-12 relative cast nothing, as coplanar ones do in the exact reference; the ancestors' only
/// on the pieces that the observer's shadows leave open: a piece they close, every fragment
/// hidden from the observer or a sliver, is in no factor's domain), each shadowed piece
/// cut into convex fragments labelled by the views that cannot see them (shadow_overlay, no
/// budget), and the fragments visible to a factor's views summed in closed form
/// (fragment_closed_form); a fragment below 1e-13 of its piece's area or thinner than 1e-10 of
/// its extent (a gap of rounding width between adjacent shadows) is taken as hidden, and a view
/// with nothing hidden on a piece takes the piece's own closed form. A shadow cast from within 1e-9 of the viewpoint's level above a piece
/// (projection from the apex) is a failure ("apex"): that piece is then taken as unshadowed.
/// \warning double precision throughout the visibility: shadow edges within rounding of the exact
/// ones.
struct FloatSplitEstimate {
  QueryEstimate estimate;
  std::vector<std::string> failures;
  std::size_t pieces = 0;       ///< convex visible fragments of the observer and ancestor domains, and unshadowed pieces
  std::size_t full_pieces = 0;  ///< receivers of the full domain (non-empty clipped pieces)
};

FloatSplitEstimate float_split(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                               const std::vector<Vec3>& ancestors);

}  // namespace vkd::fast
