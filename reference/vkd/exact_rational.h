// exact_rational.h: exact rationals and the certified floating-point filters on them (half-spaces, 3-D clipping, rings).
// Internal to the exact reference: included by the engine's files (exact_engine.h) only.
#pragma once
#include <gmpxx.h>

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "vkd/cgal_kernel.h"
#include "vkd/geometry.h"
#include "vkd/polygon_integral.h"
#include "vkd/rational_interval.h"

namespace vkd::exact_detail {

using Q = mpq_class;
using Q3 = std::array<Q, 3>;
using QTri = std::array<Q3, 3>;
using QP2 = Pt2<Q>;
using QRing = std::vector<QP2>;

using EK = cgal::ExactKernel;
using IK = cgal::InputKernel;
using EFT = EK::FT;
using EP2 = EK::Point_2;

inline Q3 q3(const Vec3& v) { return {Q(v[0]), Q(v[1]), Q(v[2])}; }

// Conservative double bounds of a rational (outward by one ulp).
inline double down(const Q& q) { return std::nextafter(q.get_d(), -HUGE_VAL); }
inline double up(const Q& q) { return std::nextafter(q.get_d(), HUGE_VAL); }

// Certified interval arithmetic (a filter, never a decision), unprotected: every operation
// assumes rounding towards +infinity, so an IVU is only ever computed inside a
// CGAL::Protect_FPU_rounding<true> scope, and such a scope holds no CGAL predicate (their static
// filters assume rounding to nearest) and no plain double arithmetic. (CGAL's protected
// Interval_nt<true> sets and restores the rounding mode in every operation, which costs more than
// the operation.) Conversions (ivu, IVU(double)) are exact or outward in any mode.
using IVU = CGAL::Interval_nt<false>;
using IVU3 = std::array<IVU, 3>;
inline IVU ivu(const Q& q) { return rational_interval(q); }

// The coordinates of a point of intervals: a pair (IVU, IVU), or CGAL's interval approximation
// of an exact point (CGAL::approx).
inline const IVU& iv_x(const std::array<IVU, 2>& p) { return p[0]; }
inline const IVU& iv_y(const std::array<IVU, 2>& p) { return p[1]; }
template <class P>
auto iv_x(const P& p) -> decltype(p.x()) { return p.x(); }
template <class P>
auto iv_y(const P& p) -> decltype(p.y()) { return p.y(); }

// Intervals that hold the average of the points that the intervals P hold (in any rounding mode:
// it sets its own).
inline IVU3 centroid_iv(const std::vector<IVU3>& P) {
  CGAL::Protect_FPU_rounding<true> upward;
  IVU3 c{IVU(0), IVU(0), IVU(0)};
  for (const IVU3& p : P)
    for (int m = 0; m < 3; ++m) c[m] += p[m];
  for (int m = 0; m < 3; ++m) c[m] /= IVU(double(P.size()));
  return c;
}

// Twice the signed area of the triangle (a, b, c) of interval points, certified (positive: c lies
// on the left of a -> b); only inside a CGAL::Protect_FPU_rounding<true> scope. A filter: where
// its sign is not certain, the caller decides on the exact points.
template <class A, class B, class C>
IVU orient_iv(const A& a, const B& b, const C& c) {
  return (iv_x(b) - iv_x(a)) * (iv_y(c) - iv_y(a)) - (iv_y(b) - iv_y(a)) * (iv_x(c) - iv_x(a));
}

// A linear functional f(q) = n . (q - o) on 3-D points, with an interval copy to filter signs.
// Either given by its exact n and o, or a side plane of a pyramid, n = (a - v) x (b - v) (or its
// negation) and o = v for a double v, whose intervals are computed in interval arithmetic at once
// and whose exact n and o only when a caller asks for them (most passes never do).
struct Halfspace {
  IVU3 niu, oiu;        // n and o as intervals
  double nd[3], od[3];  // doubles near n and o: the box filter; od is o rounded (relative error <= 2^-52)
  double ne[3] = {0, 0, 0};  // |n - nd| <= ne (0 when nd is n rounded: relative error <= 2^-52)
  double slack = 0;  // >= sum ne_m (2 M_m + |o_m|): upper_bound_on_box's allowance for ne
  Halfspace(const Q3& n_, const Q3& o_) : n_(n_), o_(o_) {
    for (int m = 0; m < 3; ++m) {
      niu[m] = ivu(n_[m]);
      oiu[m] = ivu(o_[m]);
      nd[m] = n_[m].get_d();
      od[m] = o_[m].get_d();
    }
  }
  // The side plane through v, a and b, from intervals ai, bi that hold a and b; M bounds |q_m| for
  // every point q that upper_bound_on_box will be asked about (the scene's bounding box). Only
  // inside a CGAL::Protect_FPU_rounding<true> scope. a and b must outlive the half-space.
  static Halfspace side(const Q3& a, const Q3& b, const IVU3& ai, const IVU3& bi, const Vec3& v, const Vec3& M) {
    Halfspace h;
    h.a_ = &a;
    h.b_ = &b;
    h.v_ = v;
    const IVU3 da{ai[0] - IVU(v[0]), ai[1] - IVU(v[1]), ai[2] - IVU(v[2])};
    const IVU3 db{bi[0] - IVU(v[0]), bi[1] - IVU(v[1]), bi[2] - IVU(v[2])};
    h.niu = {da[1] * db[2] - da[2] * db[1], da[2] * db[0] - da[0] * db[2], da[0] * db[1] - da[1] * db[0]};
    for (int m = 0; m < 3; ++m) {
      h.oiu[m] = IVU(v[m]);
      h.od[m] = v[m];
      h.nd[m] = h.niu[m].inf();
      const IVU d = h.niu[m] - IVU(h.nd[m]);  // holds n - nd: [0, width], rounded up
      h.ne[m] = d.sup();
    }
    IVU slack(0);
    for (int m = 0; m < 3; ++m) slack += IVU(h.ne[m]) * (IVU(2) * IVU(M[m]) + IVU(std::fabs(v[m])));
    h.slack = (slack * IVU(1 + 0x1p-50)).sup();  // the margin covers the final rounding of upper_bound_on_box
    return h;
  }
  // The plane of exact n and o held elsewhere (they must outlive the half-space and its copies):
  // the intervals and doubles now, the rationals never copied (a receiver's plane: its passes use
  // only the intervals and the box filter's doubles).
  static Halfspace of(const Q3& n, const Q3& o) {
    Halfspace h;
    h.np_ = &n;
    h.op_ = &o;
    for (int m = 0; m < 3; ++m) {
      h.niu[m] = ivu(n[m]);
      h.oiu[m] = ivu(o[m]);
      h.nd[m] = n[m].get_d();
      h.od[m] = o[m].get_d();
    }
    return h;
  }
  void flip() {  // negation is exact, for the rationals and for their bounds
    neg_ = !neg_;
    if (n_) n_ = Q3{-(*n_)[0], -(*n_)[1], -(*n_)[2]};
    else if (np_) n_ = Q3{-(*np_)[0], -(*np_)[1], -(*np_)[2]};  // made now: n() stays free of writes
    for (int m = 0; m < 3; ++m) niu[m] = -niu[m], nd[m] = -nd[m];
  }
  // The exact n and o (computed on the first call for a side plane).
  const Q3& n() const {
    if (!n_ && np_) return *np_;  // of(), not flipped
    if (!n_) {
      const Q3 v = o();
      Q3 c = cross3(sub3(*a_, v), sub3(*b_, v));
      if (neg_) c = {-c[0], -c[1], -c[2]};
      n_ = std::move(c);
    }
    return *n_;
  }
  const Q3& o() const {
    if (op_) return *op_;
    if (!o_) o_ = Q3{Q(v_[0]), Q(v_[1]), Q(v_[2])};
    return *o_;
  }
  Q eval(const Q3& q) const { return dot3(n(), sub3(q, o())); }
  // f(q) on a double point, as an interval that certainly holds the exact value; only inside a
  // CGAL::Protect_FPU_rounding<true> scope.
  IVU eval_up(const Vec3& q) const {
    return niu[0] * (IVU(q[0]) - oiu[0]) + niu[1] * (IVU(q[1]) - oiu[1]) + niu[2] * (IVU(q[2]) - oiu[2]);
  }

 private:
  Halfspace() = default;
  mutable std::optional<Q3> n_, o_;
  const Q3 *a_ = nullptr, *b_ = nullptr;  // a side plane's inputs
  const Q3 *np_ = nullptr, *op_ = nullptr;  // of()'s n and o
  Vec3 v_{};
  bool neg_ = false;
};

// Upper bound of f over an axis-aligned box (f is linear and separable), certified: plain double
// arithmetic with an a-priori bound on its error. With u = 2^-53, n~ and o~ the doubles of n and o
// (|n - n~| <= 2u|n~| when ne = 0, |o - o~| <= 2u|o~|) and c the box corner that maximizes each
// term of n~, the exact value sum n_m (c_m - o_m) differs from the double evaluation by at most
// 8u sum |n~_m| (|c_m| + |o~_m|) (input rounding 4u, the subtraction, product and three-term sum
// 4u more, each to first order; 16u is used, and an absolute 1e-300 for underflow). When n~ is
// only known to within ne (|n_m - n~_m| <= ne_m; then o = o~ = v), each term's maximum over the
// box exceeds the one at n~'s corner by at most ne_m max(|lo_m - o_m|, |hi_m - o_m|) <= ne_m
// (2 M_m + |o_m|) for a box inside [-M, M]: h.slack, rounded up. The bound is only ever used to
// prune (a node certainly outside), never to decide a predicate.
inline double upper_bound_on_box(const Halfspace& h, const CGAL::Bbox_3& b) {
  double sum = 0, mag = 0;
  for (int m = 0; m < 3; ++m) {
    const double c = h.nd[m] >= 0 ? b.max(m) : b.min(m);
    sum += h.nd[m] * (c - h.od[m]);
    mag += std::fabs(h.nd[m]) * (std::fabs(c) + std::fabs(h.od[m]));
  }
  return sum + (16 * 0x1p-53 * mag + h.slack + 1e-300);
}

// Whether the exact clip of the triangle `tri` by f >= 0 for every f of `hs` in turn
// (Sutherland-Hodgman: kept vertices, and a cut point for each edge whose ends have opposite
// strict signs) certainly leaves fewer than three vertices, so that tri meets the intersection of
// those closed half-spaces in no area; decided in interval arithmetic (a filter: false says
// nothing). While every vertex's sign is certain (strictly positive, strictly negative), the
// interval vertices hold the exact clip's vertices one to one (it could only drop repeats); any
// uncertain sign ends the filter. Only inside a CGAL::Protect_FPU_rounding<true> scope.
inline bool clip3_certainly_empty(const Triangle& tri, const std::vector<const Halfspace*>& hs) {
  std::vector<IVU3> poly, next;
  poly.reserve(8);
  next.reserve(8);
  for (const Vec3& p : tri) poly.push_back({IVU(p[0]), IVU(p[1]), IVU(p[2])});
  std::vector<IVU> f;
  for (const Halfspace* h : hs) {
    const std::size_t n = poly.size();
    f.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const IVU3& p = poly[i];
      f[i] = h->niu[0] * (p[0] - h->oiu[0]) + h->niu[1] * (p[1] - h->oiu[1]) + h->niu[2] * (p[2] - h->oiu[2]);
      if (!(f[i].inf() > 0 || f[i].sup() < 0)) return false;  // uncertain (or zero): the exact clip decides
    }
    next.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const bool in_i = f[i].inf() > 0, in_j = f[j].inf() > 0;
      if (in_i) next.push_back(poly[i]);
      if (in_i != in_j) {
        const IVU t = f[i] / (f[i] - f[j]);  // the denominator is certainly nonzero: f[i], f[j] have opposite signs
        IVU3 p;
        for (int m = 0; m < 3; ++m) p[m] = poly[i][m] + t * (poly[j][m] - poly[i][m]);
        next.push_back(p);
      }
    }
    poly.swap(next);
    if (poly.size() < 3) return true;
  }
  return false;
}

// Removes repeated and collinear vertices; returns a ring with >= 3 vertices or an empty one.
// `collinear(a, b, c)` is the exact test; the ring's points are compared exactly (==).
template <class P, class Collinear>
std::vector<P> simplify_ring(const std::vector<P>& in, const Collinear& collinear) {
  std::vector<P> r;
  for (auto& p : in)
    if (r.empty() || !(r.back() == p)) r.push_back(p);
  while (r.size() > 1 && r.front() == r.back()) r.pop_back();
  bool changed = true;
  while (changed && r.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
      const P& a = r[(i + r.size() - 1) % r.size()];
      const P& b = r[i];
      const P& c = r[(i + 1) % r.size()];
      if (collinear(a, b, c)) {
        r.erase(r.begin() + long(i));
        changed = true;
        break;
      }
    }
  }
  if (r.size() < 3) r.clear();
  return r;
}
// (Three points whose interval cross product is certainly not zero are not collinear: the exact
// cross product only where the intervals hold zero.)
inline bool collinear_q(const QP2& a, const QP2& b, const QP2& c) {
  {
    CGAL::Protect_FPU_rounding<true> upward;
    const IVU ax = ivu(a[0]), ay = ivu(a[1]);
    const IVU o = (ivu(b[0]) - ax) * (ivu(c[1]) - ay) - (ivu(b[1]) - ay) * (ivu(c[0]) - ax);
    if (o.inf() > 0 || o.sup() < 0) return false;
  }
  return cross2(a, b, c) == 0;
}
inline QRing simplify_ring(const QRing& in) { return simplify_ring(in, collinear_q); }

inline Q ring_area2(const QRing& r);

// Whether twice the signed area of r (ring_area2) is zero: in intervals first, exactly only where
// they hold zero.
inline bool ring_area_is_zero(const QRing& r) {
  {
    CGAL::Protect_FPU_rounding<true> upward;
    IVU s(0);
    for (std::size_t i = 0; i < r.size(); ++i) {
      const QP2& a = r[i];
      const QP2& b = r[(i + 1) % r.size()];
      s += ivu(a[0]) * ivu(b[1]) - ivu(a[1]) * ivu(b[0]);
    }
    if (s.inf() > 0 || s.sup() < 0) return false;
  }
  return ring_area2(r) == 0;
}

inline Q ring_area2(const QRing& r) {
  Q s = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const QP2& a = r[i];
    const QP2& b = r[(i + 1) % r.size()];
    s += a[0] * b[1] - a[1] * b[0];
  }
  return s;
}

}  // namespace vkd::exact_detail
