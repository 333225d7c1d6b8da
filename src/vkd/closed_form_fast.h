// closed_form_fast.h: the closed form of one triangle in plain double with a rigorous error bound,
// the fast path of the `closed-form` method (closed_form.cpp falls back to double-double when the
// bound does not prove the result).
//
// The piece is integrated in the triangle's barycentric coordinates lambda. On the plane, each
// kernel factor is 1 - u_m^2 = a_m b_m with a_m = 1 - u_m and b_m = 1 + u_m affine, and
//   1 - u_m(lambda)^2 = sum_ij lambda_i lambda_j (a_m,i b_m,j + a_m,j b_m,i) / 2
// over the values at the vertices of a (sub)triangle. In the box every a and b is >= 0, so the
// degree-6 product is a polynomial in lambda with nonnegative coefficients, integrated over a
// triangle by  int lambda^alpha = 2 |tau| alpha! / 8!  (Dirichlet): a sum of nonnegative terms, no
// cancellation. The values a, b at the triangle's vertices come from the exact local coordinates
// (TwoSum). Clipping by the box (a_m >= 0, b_m >= 0) is done in barycentric space, each vertex
// carrying its values with absolute error bounds (running error analysis); a vertex made on a
// face gets its exact values there (a_m = 0, b_m = 2). Any undecidable sign, or a final bound
// above 2^-44 relative, sends the triangle to the double-double path.
#pragma once

#include "vkd/geometry.h"
#include "vkd/kernel.h"

namespace vkd {

enum class FastPiece {
  Empty,      ///< provably no piece of positive area in the box: factor = area = 0
  Piece,      ///< factor and area, each within 2^-44 relative of the exact values (proved)
  Undecided,  ///< the bound proves nothing: use the double-double path
};

/// The relative error bound the fast path proves when it answers FastPiece::Piece.
constexpr double kFastClosedFormBound = 0x1p-44;

/// F = int over (triangle clipped to B(x)) of K, and the piece's area, in double (see above).
/// Assumes h > 0 and finite coordinates; no overflow or underflow (guarded: Undecided).
FastPiece fast_closed_form_piece(const Triangle& t, const KernelBox& k, const Vec3& x, double& factor, double& area);

}  // namespace vkd
