// closed_form.h: the double-precision closed-form factor (no visibility): the `closed-form` method,
// and the clipped surface pieces it integrates (reused by the Monte Carlo estimators).
#pragma once
#include <cstddef>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/kernel.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

struct ClosedForm {
  double full = 0;  ///< F of all triangles clipped to B(x)
  double area = 0;  ///< their area
};

/// One scene triangle clipped to the box B(x), in double precision, in coordinates local to x.
struct ClippedPiece {
  std::size_t triangle = 0;       ///< index of the scene triangle
  PlaneFrame<double> frame;       ///< the triangle's plane frame, in local coordinates (p - x)
  std::vector<Pt2<double>> ring;  ///< the clipped convex polygon, ccw, projection coordinates
  std::vector<Vec3> ring3;        ///< the same polygon lifted to 3-D, local coordinates (p - x)
  double factor = 0;              ///< closed-form F of the piece (area units)
  double area = 0;                ///< its area (scene units squared)
};

/// Rejection by bounding box: true when triangle t's bounding box misses B(x) (half-widths k.h)
/// by more than a relative 2^-40 (conservative: rounding of the differences is far below it).
bool outside_box(const Triangle& t, const KernelBox& k, const Vec3& x);

/// Clips every scene triangle to B(x) (Sutherland-Hodgman in the triangle's plane frame, in
/// double-double arithmetic (double_double.h) on the exact local coordinates p - x) and integrates K over each piece in closed form. Triangles outside the
/// box, degenerate ones and pieces of zero area are left out. Pieces come in scene order.
/// \warning a linear pass over all triangles (bounding-box rejection first).
/// `candidates`: when given, only these triangle indices (ascending) are considered, e.g. from an
/// acceleration structure; they must include every triangle meeting the box. `integrate` false:
/// leave `factor` 0 (samplers that need only the polygons and areas skip the closed form).
/// `factor` is the fast path's where it answers (as closed_form_full), the rings and areas are
/// always the double-double path's.
std::vector<ClippedPiece> clipped_pieces(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x,
                                         const std::vector<std::size_t>* candidates = nullptr, bool integrate = true);

/// The same algorithm as the exact reference (clip in a plane frame, integrate the degree-6
/// polynomial in closed form) in compensated double precision: coordinates local to x taken
/// exactly (TwoSum), then double-double arithmetic (error-free TwoSum / fma TwoProduct), and
/// 1 - u^2 formed as (1 - u)(1 + u); each piece rounded once to double. Relative error at most
/// 1e-12 on cases/stiff (tests/stiff), where plain double loses up to ~1e-8. Each triangle goes
/// first through the fast path (closed_form_fast.h: plain double, barycentric clipping, a
/// nonnegative degree-6 expansion, a rigorous running error bound), which answers when it proves
/// 2^-44 relative (almost always on ordinary geometry), else through the double-double path.
/// \warning one square root per triangle (the area element); not exact: rounding remains.
ClosedForm closed_form_full(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x);

}  // namespace vkd
