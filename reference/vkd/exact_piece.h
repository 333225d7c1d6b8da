// exact_piece.h: the exact geometry of one domain piece and its closed-form integral. No CGAL type
// appears here; it is shared by exact_domains.cpp (which builds pieces) and exact_cells.cpp
// (which splits them into convex cells), so that both integrate by the very same formula.
#pragma once
#include <gmpxx.h>

#include <array>
#include <vector>

#include "vkd/exact_number.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

/// A piece exactly as computed: rational rings in the projection coordinates of its triangle's
/// plane frame (outer ring counter-clockwise, then holes clockwise).
struct ExactPieceGeometry {
  PlaneFrame<mpq_class> frame;
  std::vector<std::vector<Pt2<mpq_class>>> rings;
};

/// Exact F and area of the polygon with holes `rings` of plane `f`, added to `factor` and `area`:
/// the closed-form ring integrals (fan from the first vertex of the outer ring) times the area
/// element |N| / |N_k|. `x` is the box centre, `invh` the inverse half-widths, both exact.
inline void integrate_rings(const PlaneFrame<mpq_class>& f, const std::vector<std::vector<Pt2<mpq_class>>>& rings,
                            const std::array<mpq_class, 3>& x, const std::array<mpq_class, 3>& invh,
                            SqrtSum& factor, SqrtSum& area) {
  using Q = mpq_class;
  if (rings.empty() || rings[0].empty()) return;
  RingIntegral<Q> ri;
  auto to_u = [&](const Pt2<Q>& p) {
    std::array<Q, 3> P = f.lift(p);
    return std::array<Q, 3>{(P[0] - x[0]) * invh[0], (P[1] - x[1]) * invh[1], (P[2] - x[2]) * invh[2]};
  };
  const Pt2<Q> o = rings[0][0];
  for (const auto& r : rings) add_ring(ri, r, o, to_u);
  Q nk = f.N[f.k] < 0 ? Q(-f.N[f.k]) : f.N[f.k];
  Q kern = ri.kernel * Q(27, 64) / nk;
  Q ar = ri.area / nk;
  const Q v[3] = {f.N[0], f.N[1], f.N[2]};
  if (kern > 0) factor.add_times_norm(kern, v);
  if (ar > 0) area.add_times_norm(ar, v);
}

}  // namespace vkd
