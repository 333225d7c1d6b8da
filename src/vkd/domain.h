// domain.h: kernel domains as data: surface pieces with their exact areas and kernel integrals.
// Filled by the exact reference (reference/vkd/exact_domains.h), read by the writers (src/io/):
// no CGAL type appears here.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "vkd/exact_number.h"
#include "vkd/geometry.h"

namespace vkd {

struct ExactPieceGeometry;  // a piece's exact rings in its plane frame: reference/vkd/exact_piece.h

/// A convex, hole-free part of a piece, for output formats whose polygons cannot have holes (VTK).
/// Filled by split_cells() (exact_cells.h); the cells of a piece partition it exactly.
struct DomainCell {
  std::vector<Vec3> ring;   ///< counter-clockwise in the piece's frame, exact vertices rounded to double
  SqrtSum area;             ///< exact area of the cell
  SqrtSum kernel_integral;  ///< exact F of the cell; the cells of a piece sum to its kernel_integral
};

/// One planar piece of a domain: a polygon with holes on scene triangle `triangle`. Rings are
/// given in scene units, the exact vertices rounded to double (outer ring first, then holes).
struct DomainPiece {
  std::size_t triangle = 0;
  std::vector<std::vector<Vec3>> rings;
  SqrtSum area;             ///< exact area of the piece
  SqrtSum kernel_integral;  ///< exact F of the piece; the pieces of a domain sum to its factor
  std::shared_ptr<const ExactPieceGeometry> exact;  ///< the exact rings (kept with the piece)
  std::vector<DomainCell> cells;                    ///< empty until split_cells()
};

/// A set of surface pieces D with its exact factor F(D) and area.
struct Domain {
  SqrtSum factor, area;
  std::vector<DomainPiece> pieces;  ///< filled when ExactOptions::keep_pieces
};

}  // namespace vkd
