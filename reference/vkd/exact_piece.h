// exact_piece.h: the exact geometry of one domain piece and its closed-form integral. No CGAL type
// appears here; it is shared by the engine (exact_receivers.cpp integrates pieces) and
// exact_cells.cpp (which splits them into convex cells), so that both integrate by the very same
// formula.
#pragma once
#include <gmpxx.h>

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "vkd/dd_interval.h"
#include "vkd/exact_number.h"
#include "vkd/mpfr_interval.h"
#include "vkd/piece_finish.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

using PieceInterval = MpfrInterval<192>;  // the deferred kernel integrals' refined enclosures

/// A certified double-double enclosure of a rational (dd_interval.h): exact when q is a double;
/// else hi = q truncated, lo = (q - hi) truncated (hi + lo is renormalized exactly), and the radius
/// bounds the truncation of lo (less than one ulp of lo, <= 2^-52 |lo|).
inline DDInterval dd_interval(const mpq_class& q) {
  const double hi = q.get_d();
  if (is_double(q)) return DDInterval(hi);
  // rest = q - hi = a/b - M 2^x as one fraction of integers (hi = M 2^x, M of 53 bits), left
  // uncanonical: mpq_get_d divides, so lo is the same truncated quotient as of the reduced rest
  // (the gcd and the double's conversion to a rational saved).
  double lo = 0;
  if (hi != 0) {
    thread_local mpq_class rest;
    thread_local mpz_class m;
    int ex;
    const double fr = std::frexp(hi, &ex);
    mpz_set_d(m.get_mpz_t(), std::ldexp(fr, 53));  // hi = m 2^(ex - 53), m an integer
    const long x = long(ex) - 53;
    mpz_ptr rn = mpq_numref(rest.get_mpq_t()), rd = mpq_denref(rest.get_mpq_t());
    if (x >= 0) {
      mpz_mul(rn, m.get_mpz_t(), q.get_den_mpz_t());
      mpz_mul_2exp(rn, rn, mp_bitcnt_t(x));
      mpz_sub(rn, q.get_num_mpz_t(), rn);
      mpz_set(rd, q.get_den_mpz_t());
    } else {
      mpz_mul(rd, m.get_mpz_t(), q.get_den_mpz_t());
      mpz_mul_2exp(rn, q.get_num_mpz_t(), mp_bitcnt_t(-x));
      mpz_sub(rn, rn, rd);
      mpz_mul_2exp(rd, q.get_den_mpz_t(), mp_bitcnt_t(-x));
    }
    lo = mpq_get_d(rest.get_mpq_t());
  }
  return DDInterval::around(DD::fast_two_sum(hi, lo), std::fabs(lo) * 0x1p-52 + 0x1p-1000);
}

/// What the integrals of the pieces of one plane share, computed once per plane (receiver): the
/// frame, its lift coefficients as double-double intervals, and the area element 1 / |N_k| times
/// |N|, the latter reduced once (exact_number.h).
struct PieceFrame {
  PlaneFrame<mpq_class> frame;
  DDInterval alpha_dd, beta_dd, gamma_dd;
  mpq_class inv_nk;          // 1 / |N_k|
  mpq_class kernel_coef;     // (27/64) / |N_k|: F = kernel_coef x (the ring kernel integral) x |N|
  ReducedNorm norm;          // |N|
  explicit PieceFrame(PlaneFrame<mpq_class> f)
      : frame(std::move(f)), alpha_dd(dd_interval(frame.alpha)), beta_dd(dd_interval(frame.beta)),
        gamma_dd(dd_interval(frame.gamma)), inv_nk(1 / abs(frame.N[frame.k])),
        kernel_coef(inv_nk * kernel_27_64()), norm(reduced_norm(frame.N.data())) {}
  static const mpq_class& kernel_27_64() {  // kernel_constant, made once
    static const mpq_class c = kernel_constant<mpq_class>();
    return c;
  }
  // (inv_nk is exact_area_element's coefficient and kernel_coef finish_piece's factor for a
  // kernel integral of 1, without their copies of N.)
};

/// The kernel box of a query: its centre x and inverse half-widths invh, exact and as intervals.
struct PieceBox {
  std::array<mpq_class, 3> x, invh;
  std::array<PieceInterval, 3> xi, hi;
  std::array<DDInterval, 3> x_dd, invh_dd;
  PieceBox(const std::array<mpq_class, 3>& x_, const std::array<mpq_class, 3>& invh_)
      : x(x_), invh(invh_), xi{PieceInterval(x_[0]), PieceInterval(x_[1]), PieceInterval(x_[2])},
        hi{PieceInterval(invh_[0]), PieceInterval(invh_[1]), PieceInterval(invh_[2])},
        x_dd{dd_interval(x_[0]), dd_interval(x_[1]), dd_interval(x_[2])},
        invh_dd{dd_interval(invh_[0]), dd_interval(invh_[1]), dd_interval(invh_[2])} {}
};

/// A piece's rings as certified double-double enclosures, made at once, and their exact
/// rationals, made once by `exact` on the first call of exact() (thread-safe).
class LazyRings {
 public:
  using Rings = std::vector<std::vector<Pt2<mpq_class>>>;
  LazyRings(std::vector<std::vector<Pt2<DDInterval>>> dd, std::function<Rings()> exact)
      : dd_(std::move(dd)), make_(std::move(exact)) {}
  const Rings& exact() const {
    std::call_once(once_, [this] { q_ = make_(); });
    return q_;
  }
  const std::vector<std::vector<Pt2<DDInterval>>>& dd() const { return dd_; }

 private:
  std::vector<std::vector<Pt2<DDInterval>>> dd_;
  std::function<Rings()> make_;
  mutable std::once_flag once_;
  mutable Rings q_;
};

/// A piece exactly as computed: rational rings in the projection coordinates of its triangle's
/// plane frame (outer ring counter-clockwise, then holes clockwise), given as rationals (`rings`)
/// or, when `lazy` is set, as enclosures whose rationals are made only when asked for (exact_rings()).
struct ExactPieceGeometry {
  std::shared_ptr<const PieceFrame> plane;
  std::vector<std::vector<Pt2<mpq_class>>> rings;
  std::shared_ptr<const LazyRings> lazy;
  const PlaneFrame<mpq_class>& frame() const { return plane->frame; }
  /// The exact rings (of `lazy` when set, else `rings`).
  const std::vector<std::vector<Pt2<mpq_class>>>& exact_rings() const { return lazy ? lazy->exact() : rings; }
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
  const Pt2<Q>& o = rings[0][0];  // a reference: add_ring skips the fan triangles at o itself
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

/// The ring kernel integral of a piece (exact_ring_integral's, without the area) as an
/// enclosure in the interval type I, from its rings `rings` (f's projection coordinates) already
/// converted to I (convert_rings), the plane and box data taken from `lift` (alpha, beta, gamma)
/// and `xb`, `hb` (x and invh) as I.
template <class I>
I ring_kernel_enclosure_of(const PlaneFrame<mpq_class>& f, const std::vector<std::vector<Pt2<I>>>& rings,
                           const std::array<I, 3>& lift, const std::array<I, 3>& xb, const std::array<I, 3>& hb) {
  auto to_u = [&](const Pt2<I>& p) {
    std::array<I, 3> P;
    P[f.i] = p[0];
    P[f.j] = p[1];
    P[f.k] = lift[0] * p[0] + lift[1] * p[1] + lift[2];
    return std::array<I, 3>{(P[0] - xb[0]) * hb[0], (P[1] - xb[1]) * hb[1], (P[2] - xb[2]) * hb[2]};
  };
  RingIntegral<I> ri;
  for (const auto& r : rings) add_ring(ri, r, rings[0][0], to_u);
  return ri.kernel;
}

/// The piece's rings converted to I by `conv`.
template <class I, class Conv>
std::vector<std::vector<Pt2<I>>> convert_rings(const ExactPieceGeometry& g, const Conv& conv) {
  const auto& rings = g.exact_rings();
  std::vector<std::vector<Pt2<I>>> out(rings.size());
  for (std::size_t r = 0; r < rings.size(); ++r) {
    out[r].reserve(rings[r].size());
    for (const auto& p : rings[r]) out[r].push_back({conv(p[0]), conv(p[1])});
  }
  return out;
}

/// The same for the piece g, its rings converted by `conv` (mpq -> I, outward).
template <class I, class Conv>
I ring_kernel_enclosure(const ExactPieceGeometry& g, const std::array<I, 3>& lift, const std::array<I, 3>& xb,
                        const std::array<I, 3>& hb, const Conv& conv) {
  return ring_kernel_enclosure_of<I>(g.frame(), convert_rings<I>(g, conv), lift, xb, hb);
}

/// Twice the area of a piece's rings in projection coordinates (fan from the outer ring's first
/// vertex, holes clockwise), in the number type of the rings: exact for rationals, an enclosure for
/// intervals.
template <class T>
T rings_area2(const std::vector<std::vector<Pt2<T>>>& rings) {
  T a2(0);
  const Pt2<T>& o = rings[0][0];
  for (const auto& r : rings)
    for (std::size_t e = 0; e < r.size() && r.size() >= 3; ++e) a2 = a2 + cross2(o, r[e], r[(e + 1) % r.size()]);
  return a2;
}

/// The DD enclosure m +- r as two MPFR numbers lo <= hi at DeferredRational's refine precision,
/// rounded outward (m.hi is exact there); `scale` (a power of two) multiplies both exactly.
inline void dd_to_mpfr(const DDInterval& v, mpfr_t lo, mpfr_t hi, double scale = 1) {
  mpfr_init2(lo, DeferredRational::kRefinePrecision);
  mpfr_init2(hi, DeferredRational::kRefinePrecision);
  const DD& m = v.mid();
  mpfr_set_d(lo, m.hi, MPFR_RNDD);
  mpfr_add_d(lo, lo, m.lo, MPFR_RNDD);
  mpfr_sub_d(lo, lo, v.rad(), MPFR_RNDD);
  mpfr_set_d(hi, m.hi, MPFR_RNDU);
  mpfr_add_d(hi, hi, m.lo, MPFR_RNDU);
  mpfr_add_d(hi, hi, v.rad(), MPFR_RNDU);
  mpfr_mul_d(lo, lo, scale, MPFR_RNDD);
  mpfr_mul_d(hi, hi, scale, MPFR_RNDU);
}

/// The same as integrate_rings, with the kernel integral deferred: the closed form is evaluated
/// now in certified double-double arithmetic (dd_interval.h) on the exact vertices, an enclosure
/// of the exact value (relative width ~1e-30); if a rounding needs more, in outward-rounded MPFR
/// interval arithmetic (192 bits); and exactly (as integrate_rings does) only if that does not
/// decide either, or a comparison needs it (exact_number.h). The area likewise: its double-double
/// enclosure now, exactly (rings_area2 in rationals) on demand; exactly at once when the enclosure
/// does not show it positive. `geom` and `box` are shared by the deferred computations.
inline void integrate_rings_deferred(std::shared_ptr<const ExactPieceGeometry> geom, std::shared_ptr<const PieceBox> box,
                                     SqrtSum& factor, SqrtSum& area) {
  using Q = mpq_class;
  const PieceFrame& pf = *geom->plane;
  // The vertices' enclosures: those of lazy rings (whose rationals wait for a fallback), else
  // made from the rationals.
  std::vector<std::vector<Pt2<DDInterval>>> converted;
  if (!geom->lazy) {
    if (geom->rings.empty() || geom->rings[0].empty()) return;
    converted = convert_rings<DDInterval>(*geom, [](const Q& q) { return dd_interval(q); });
  }
  const std::vector<std::vector<Pt2<DDInterval>>>& dd = geom->lazy ? geom->lazy->dd() : converted;
  if (dd.empty() || dd[0].empty()) return;
  // F = kernel_coef x K x |N| with K the deferred number below (finish_piece's formula); the area
  // (A2 / 2) x inv_nk x |N|.
  const DDInterval K = ring_kernel_enclosure_of<DDInterval>(pf.frame, dd, {pf.alpha_dd, pf.beta_dd, pf.gamma_dd},
                                                            box->x_dd, box->invh_dd);
  if (!(K == DDInterval(0))) {
    mpfr_t lo, hi;
    dd_to_mpfr(K, lo, hi);
    auto refine = [geom, box](mpfr_ptr rlo, mpfr_ptr rhi) {
      const PlaneFrame<Q>& f = geom->frame();
      const PieceInterval k = ring_kernel_enclosure<PieceInterval>(
          *geom, {PieceInterval(f.alpha), PieceInterval(f.beta), PieceInterval(f.gamma)}, box->xi, box->hi,
          [](const Q& q) { return PieceInterval(q); });
      mpfr_set(rlo, k.lo(), MPFR_RNDD);
      mpfr_set(rhi, k.hi(), MPFR_RNDU);
    };
    auto c = std::make_shared<const DeferredRational>(lo, hi, std::move(refine), [geom, box] {
      return exact_ring_integral(geom->frame(), geom->exact_rings(), box->x, box->invh).kernel;
    });
    mpfr_clear(lo);
    mpfr_clear(hi);
    factor.add_times_norm(pf.kernel_coef, std::move(c), pf.norm);
  }
  const DDInterval A2 = rings_area2(dd);
  if (A2.certainly_positive()) {  // certainly positive: deferred (enclosure of A2 / 2, halved exactly)
    mpfr_t lo, hi;
    dd_to_mpfr(A2, lo, hi, 0.5);
    auto c = std::make_shared<const DeferredRational>(lo, hi, [geom] {
      Q a = rings_area2(geom->exact_rings());
      return Q(a / 2);
    });
    mpfr_clear(lo);
    mpfr_clear(hi);
    area.add_times_norm(pf.inv_nk, std::move(c), pf.norm);
  } else {  // exactly, at once
    const Q area_coef = rings_area2(geom->exact_rings()) / 2 * pf.inv_nk;
    if (area_coef > 0) area.add_times_norm(area_coef, pf.norm);
  }
}

}  // namespace vkd
