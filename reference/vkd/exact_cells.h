// exact_cells.h: splitting domain pieces into convex, hole-free cells, exactly (for VTK output,
// whose polygons cannot have holes and are integrated by ParaView as fans from their first vertex).
#pragma once
#include "vkd/exact_domains.h"

namespace vkd {

/// Fills `cells` of every piece of `d`. A piece that is a single convex ring stays one cell; any
/// other piece (non-convex, or with holes) is triangulated exactly (constrained Delaunay
/// triangulation of its exact rings on CGAL's exact kernel), one cell per triangle. Each cell's
/// area and kernel_integral are computed exactly by the same closed form as the piece, so the cells
/// of a piece sum exactly to the piece, and those of the domain to its factor and area.
/// `k` and `x` must be those of the query that produced `d`. Throws std::logic_error when a piece
/// carries no exact geometry.
void split_cells(Domain& d, const KernelBox& k, const Vec3& x);

}  // namespace vkd
