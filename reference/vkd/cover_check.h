// cover_check.h: an exact test of whether some occluders hide a whole receiver from a viewpoint,
// without constructing a single point. No CGAL kernel here: a translation unit of its own.
//
// Geometry. On the receiver's plane, what a scene triangle T hides from v (the points p whose
// open segment (v, p) crosses T) is, up to its boundary, the intersection of four half-planes:
// the traces of the three planes through v and an edge of T (the side of T's third vertex) and
// the trace of T's plane (the side away from v). That holds wherever T lies (across the
// receiver's plane, behind it, beyond v's level): nothing is clipped. The receiver minus each
// occluder's region in turn is a set of convex pieces; when none is left, the receiver is hidden.
//
// Exactness. Pieces are cycles of lines; a vertex is the meeting point of two consecutive lines,
// and the sign of a line h there is sign(det[L_a; L_b; h]) * sign(a_a b_b - b_a a_b). Each sign is
// decided symbolically first (h is one of the two lines, or passes through a scene point that both
// pass through), then in certified interval arithmetic, and only then exactly on rationals (every
// line's coefficients are exact polynomials of the double inputs). No epsilon decides anything; a
// piece is kept only when one of its vertices lies strictly inside, so every piece has area.
#pragma once
#include <gmpxx.h>

#include <cstddef>
#include <memory>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

/// The check gives up (the caller goes on another way) beyond this many pieces.
constexpr std::size_t kCoverCheckMaxPieces = 64;

/// What a set of occluders leaves of one receiver seen from one viewpoint, exactly.
class CoverCheck {
 public:
  /// `frame` is the receiver's plane frame, `ring` its polygon in the frame's projection
  /// coordinates (counter-clockwise, no repeated or collinear vertex), `ring_points` the scene
  /// vertices at the ring's vertices when the ring is the whole scene triangle (they let lines
  /// through a shared vertex be recognised without arithmetic), else empty. `v`, the viewpoint,
  /// must not lie in the receiver's plane. Scene units throughout. `frame` and `ring` must
  /// outlive the check (exact coefficients are made from them when a sign needs them).
  CoverCheck(const PlaneFrame<mpq_class>& frame, const std::vector<Pt2<mpq_class>>& ring,
             const std::vector<Vec3>& ring_points, const Vec3& v);
  ~CoverCheck();
  CoverCheck(const CoverCheck&) = delete;
  CoverCheck& operator=(const CoverCheck&) = delete;

  /// Removes what scene triangle T hides. A degenerate T, a T whose plane contains v and a T
  /// coplanar with the receiver hide nothing (the exact engine's rules). False when the pieces
  /// would exceed `max_pieces`: the check gives up and says nothing.
  bool subtract(const Triangle& T, std::size_t max_pieces = kCoverCheckMaxPieces);

  /// Nothing of the receiver is left (up to a set of zero area).
  bool empty() const;
  /// The number of convex pieces left.
  std::size_t pieces() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkd
