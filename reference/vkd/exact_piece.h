// exact_piece.h: the exact geometry of one domain piece and its closed-form integral. No CGAL type
// appears here; it is shared by exact_domains.cpp (which builds pieces) and exact_cells.cpp
// (which splits them into convex cells), so that both integrate by the very same formula.
#pragma once
#include <gmpxx.h>

#include <array>
#include <memory>
#include <vector>

#include "vkd/exact_number.h"
#include "vkd/mpfr_interval.h"
#include "vkd/piece_finish.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

using PieceInterval = MpfrInterval<192>;  // the deferred kernel integrals' enclosures

/// What the integrals of the pieces of one plane share, computed once per plane (receiver): the
/// frame, its lift coefficients as intervals, and the area element 1 / |N_k| times |N|, the
/// latter reduced once (exact_number.h).
struct PieceFrame {
  PlaneFrame<mpq_class> frame;
  PieceInterval alpha, beta, gamma;
  mpq_class inv_nk;          // 1 / |N_k|
  mpq_class kernel_coef;     // (27/64) / |N_k|: F = kernel_coef x (the ring kernel integral) x |N|
  ReducedNorm norm;          // |N|
  explicit PieceFrame(const PlaneFrame<mpq_class>& f)
      : frame(f), alpha(f.alpha), beta(f.beta), gamma(f.gamma), norm(reduced_norm(f.N.data())) {
    const ScaledNorm<mpq_class> e = exact_area_element(f);
    inv_nk = e.coef;
    kernel_coef = finish_piece(RingIntegral<mpq_class>{mpq_class(1), mpq_class(0)}, e).factor.coef;
  }
};

/// The kernel box of a query: its centre x and inverse half-widths invh, exact and as intervals.
struct PieceBox {
  std::array<mpq_class, 3> x, invh;
  std::array<PieceInterval, 3> xi, hi;
  PieceBox(const std::array<mpq_class, 3>& x_, const std::array<mpq_class, 3>& invh_)
      : x(x_), invh(invh_), xi{PieceInterval(x_[0]), PieceInterval(x_[1]), PieceInterval(x_[2])},
        hi{PieceInterval(invh_[0]), PieceInterval(invh_[1]), PieceInterval(invh_[2])} {}
};

/// A piece exactly as computed: rational rings in the projection coordinates of its triangle's
/// plane frame (outer ring counter-clockwise, then holes clockwise).
struct ExactPieceGeometry {
  std::shared_ptr<const PieceFrame> plane;
  std::vector<std::vector<Pt2<mpq_class>>> rings;
  const PlaneFrame<mpq_class>& frame() const { return plane->frame; }
};

/// The exact ring integrals (kernel without (3/4)^3 and area, both in projection coordinates) of
/// the polygon with holes `rings` of plane `f`, by a fan from the first vertex of the outer ring.
/// `x` is the box centre, `invh` the inverse half-widths, both exact.
inline RingIntegral<mpq_class> exact_ring_integral(const PlaneFrame<mpq_class>& f,
                                                   const std::vector<std::vector<Pt2<mpq_class>>>& rings,
                                                   const std::array<mpq_class, 3>& x, const std::array<mpq_class, 3>& invh) {
  using Q = mpq_class;
  RingIntegral<Q> ri;
  if (rings.empty() || rings[0].empty()) return ri;
  auto to_u = [&](const Pt2<Q>& p) {
    std::array<Q, 3> P = f.lift(p);
    return std::array<Q, 3>{(P[0] - x[0]) * invh[0], (P[1] - x[1]) * invh[1], (P[2] - x[2]) * invh[2]};
  };
  const Pt2<Q> o = rings[0][0];
  for (const auto& r : rings) add_ring(ri, r, o, to_u);
  return ri;
}

/// Exact F and area of the polygon with holes `rings` of plane `f`, added to `factor` and `area`:
/// the closed-form ring integrals times the area element |N| / |N_k|.
inline void integrate_rings(const PlaneFrame<mpq_class>& f, const std::vector<std::vector<Pt2<mpq_class>>>& rings,
                            const std::array<mpq_class, 3>& x, const std::array<mpq_class, 3>& invh,
                            SqrtSum& factor, SqrtSum& area) {
  using Q = mpq_class;
  if (rings.empty() || rings[0].empty()) return;
  const PieceValues<ScaledNorm<Q>> p = finish_piece(exact_ring_integral(f, rings, x, invh), exact_area_element(f));
  if (p.factor.coef > 0) factor.add_times_norm(p.factor.coef, p.factor.v.data());
  if (p.area.coef > 0) area.add_times_norm(p.area.coef, p.area.v.data());
}

/// The same as integrate_rings, with the kernel integral deferred: the closed form is evaluated
/// now in outward-rounded MPFR interval arithmetic (192 bits) on the exact vertices, a certified
/// enclosure of the exact value, and exactly (as integrate_rings does) only if a rounding or a
/// comparison needs it (exact_number.h). The area is exact at once (it is cheap). `geom` and
/// `box` are shared by the deferred computation.
inline void integrate_rings_deferred(std::shared_ptr<const ExactPieceGeometry> geom, std::shared_ptr<const PieceBox> box,
                                     SqrtSum& factor, SqrtSum& area) {
  using Q = mpq_class;
  using I = PieceInterval;
  const PieceFrame& pf = *geom->plane;
  const PlaneFrame<Q>& f = pf.frame;
  const auto& rings = geom->rings;
  if (rings.empty() || rings[0].empty()) return;
  // Exact area: sum of the fan determinants / 2.
  Q ar = 0;
  const Pt2<Q> o = rings[0][0];
  for (const auto& r : rings)
    for (std::size_t e = 0; e < r.size() && r.size() >= 3; ++e) ar += cross2(o, r[e], r[(e + 1) % r.size()]);
  ar /= 2;
  // The kernel integral as an enclosure: inputs converted outward, every operation outward.
  const auto &xi = box->xi, &hi = box->hi;
  auto to_u = [&](const Pt2<I>& p) {
    std::array<I, 3> P;
    P[f.i] = p[0];
    P[f.j] = p[1];
    P[f.k] = pf.alpha * p[0] + pf.beta * p[1] + pf.gamma;
    return std::array<I, 3>{(P[0] - xi[0]) * hi[0], (P[1] - xi[1]) * hi[1], (P[2] - xi[2]) * hi[2]};
  };
  RingIntegral<I> ri;
  const Pt2<I> oi{I(o[0]), I(o[1])};
  for (const auto& r : rings) {
    std::vector<Pt2<I>> ring;
    ring.reserve(r.size());
    for (const auto& p : r) ring.push_back({I(p[0]), I(p[1])});
    add_ring(ri, ring, oi, to_u);
  }
  // F = kernel_coef x K x |N| with K the deferred number below (finish_piece's formula); the area
  // ar x inv_nk x |N|.
  const I& K = ri.kernel;
  if (!(mpfr_zero_p(K.lo()) && mpfr_zero_p(K.hi()))) {
    auto c = std::make_shared<const DeferredRational>(K.lo(), K.hi(), [geom, box] {
      return exact_ring_integral(geom->frame(), geom->rings, box->x, box->invh).kernel;
    });
    factor.add_times_norm(pf.kernel_coef, std::move(c), pf.norm);
  }
  const Q area_coef = ar * pf.inv_nk;
  if (area_coef > 0) area.add_times_norm(area_coef, pf.norm);
}

}  // namespace vkd
