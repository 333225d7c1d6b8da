// split_visibility.h: visible kernel domains by polygon splitting, templated on the number type.
//
// The algorithm of the exact reference without CGAL: each scene triangle is clipped to B(x) in its
// plane frame; for a viewpoint v, every other triangle is clipped to the pyramid conv(v, R) over
// the receiver R and centrally projected onto R's plane; the visible part is R minus the union of
// these convex shadows, kept as disjoint convex pieces (a convex difference splits a piece along
// the shadow's edges). Instantiated with `mpq_class` it is exact and serves as an independent
// check of the reference's CGAL Boolean operations (tests/src/split_visibility_test.cpp). Its
// free templates (ring_area2, convex_hull, split_convex) are also the convex splitting of the
// double-precision shadow overlay (src/fast/shadow_regions.*: mc-cv and float-split); the class
// in double was the first float-split (slower than exact on Sponza, with piece-budget failures).
// All coordinates are local to x (p - x): exact for mpq_class, rounded once for double.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <type_traits>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/kernel.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

template <class T>
using P3 = std::array<T, 3>;

/// Per-triangle integrals of a domain before the area element: F_t = (27/64) kernel |N|/|N_k|.
template <class T>
struct SplitTerm {
  std::size_t triangle = 0;
  PlaneFrame<T> frame;
  RingIntegral<T> integral;
};

/// A domain as per-receiver terms plus the convex pieces (projection coordinates).
template <class T>
struct SplitDomain {
  std::vector<SplitTerm<T>> terms;
  std::vector<std::vector<std::vector<Pt2<T>>>> pieces;  ///< per term, its convex pieces
};

template <class T>
struct SplitResult {
  SplitDomain<T> full;
  std::optional<SplitDomain<T>> observer;
  std::vector<SplitDomain<T>> ancestors;
};

/// Thrown when splitting exceeds its piece budget (counted as a failure by float-split).
struct SplitBudgetExceeded : std::runtime_error {
  SplitBudgetExceeded() : std::runtime_error("polygon splitting exceeded its piece budget") {}
};

/// Twice the signed area of a ring (projection coordinates; counter-clockwise positive).
template <class T>
T ring_area2(const std::vector<Pt2<T>>& r) {
  T s(0);
  for (std::size_t i = 0; i < r.size(); ++i) s += cross2(r[0], r[i], r[(i + 1) % r.size()]);
  return s;
}

/// Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped; empty when
/// fewer than 3 points are not collinear.
template <class T>
std::vector<Pt2<T>> convex_hull(std::vector<Pt2<T>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return {};
  std::vector<Pt2<T>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && !(cross2(h[k - 2], h[k - 1], p[i]) > T(0))) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && !(cross2(h[k - 2], h[k - 1], p[i - 1]) > T(0))) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

namespace detail {
// split_convex, with `outside` optional: null builds nothing outside, by the same operations on
// the inside part.
template <class T>
std::vector<Pt2<T>> split_convex_into(const std::vector<Pt2<T>>& p, const std::vector<Pt2<T>>& s,
                                      std::vector<std::vector<Pt2<T>>>* outside) {
  std::vector<Pt2<T>> rest = p;
  for (std::size_t e = 0; e < s.size() && rest.size() >= 3; ++e) {
    const Pt2<T>& a = s[e];
    const Pt2<T>& b = s[(e + 1) % s.size()];
    const std::array<T, 3> in = {-(b[1] - a[1]), b[0] - a[0], (b[1] - a[1]) * a[0] - (b[0] - a[0]) * a[1]};
    // Wholly inside or wholly outside this edge's line: no clipping (what the clips would give).
    bool all_in = true, all_out = true;
    for (const auto& q : rest) {
      const T f = in[0] * q[0] + in[1] * q[1] + in[2];
      all_in = all_in && f >= T(0);
      all_out = all_out && f < T(0);
    }
    if (all_in) continue;
    if (all_out) {
      if (outside && ring_area2(rest) > T(0)) outside->push_back(std::move(rest));
      return {};
    }
    if (outside) {
      std::vector<Pt2<T>> out = clip_halfplane(rest, {-in[0], -in[1], -in[2]});
      if (out.size() >= 3 && ring_area2(out) > T(0)) outside->push_back(std::move(out));
    }
    rest = clip_halfplane(rest, in);
  }
  return rest;
}
}  // namespace detail

/// Splits the convex polygon p along the edges of the convex ccw polygon s: the convex pieces of
/// p outside s (positive area) are appended to `outside`, and p's part inside s is returned
/// (fewer than 3 vertices when p and s do not overlap).
template <class T>
std::vector<Pt2<T>> split_convex(const std::vector<Pt2<T>>& p, const std::vector<Pt2<T>>& s,
                                 std::vector<std::vector<Pt2<T>>>& outside) {
  return detail::split_convex_into(p, s, &outside);
}

/// The part of the convex polygon p inside the convex ccw polygon s: what split_convex returns,
/// by the very same operations, without building the pieces outside.
template <class T>
std::vector<Pt2<T>> clip_convex(const std::vector<Pt2<T>>& p, const std::vector<Pt2<T>>& s) {
  return detail::split_convex_into<T>(p, s, nullptr);
}

template <class T>
class SplitVisibility {
 public:
  /// `candidates(lo, hi)` lists the indices of triangles whose bounding boxes may meet the box
  /// lo..hi (scene units, conservative); `max_pieces` bounds the convex pieces per receiver.
  SplitVisibility(const std::vector<Triangle>& tris,
                  std::function<std::vector<std::size_t>(const Vec3&, const Vec3&)> candidates,
                  std::size_t max_pieces = 20000)
      : tris_(tris), candidates_(std::move(candidates)), max_pieces_(max_pieces) {}

  SplitResult<T> query(const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                       const std::vector<Vec3>& ancestors) const {
    SplitResult<T> res;
    const P3<T> lo = {T(-k.h[0]), T(-k.h[1]), T(-k.h[2])}, hi = {T(k.h[0]), T(k.h[1]), T(k.h[2])};
    std::vector<Receiver> rs;
    for (std::size_t t : candidates_(x - k.h, x + k.h)) {
      Receiver r;
      r.t = t;
      const auto tri = local(t, x);
      if (!r.f.init(tri)) continue;
      r.ring = r.f.clip_to_box(r.f.ccw_ring(tri), lo, hi);
      if (r.ring.size() < 3 || !(area2(r.ring) > T(0))) continue;
      r.centroid = {T(0), T(0), T(0)};
      for (const auto& p : r.ring) {
        P3<T> P = r.f.lift(p);
        r.ring3.push_back(P);
        for (int m = 0; m < 3; ++m) r.centroid[m] += P[m];
      }
      for (int m = 0; m < 3; ++m) r.centroid[m] /= T(double(r.ring.size()));
      rs.push_back(std::move(r));
    }
    auto add = [&](SplitDomain<T>& d, const Receiver& r, const std::vector<std::vector<Pt2<T>>>& pieces) {
      if (pieces.empty()) return;
      SplitTerm<T> term{r.t, r.f, {}};
      auto to_u = [&](const Pt2<T>& p) {
        P3<T> P = r.f.lift(p);
        return std::array<T, 3>{P[0] / T(k.h[0]), P[1] / T(k.h[1]), P[2] / T(k.h[2])};
      };
      for (const auto& pc : pieces) add_ring(term.integral, pc, pc[0], to_u);
      d.terms.push_back(term);
      d.pieces.push_back(pieces);
    };
    std::vector<std::vector<std::vector<Pt2<T>>>> vis_y(rs.size());
    for (std::size_t i = 0; i < rs.size(); ++i) add(res.full, rs[i], {rs[i].ring});
    if (!y) return res;
    res.observer.emplace();
    for (std::size_t i = 0; i < rs.size(); ++i) {
      vis_y[i] = visible(rs[i], *y, x, {rs[i].ring});
      add(*res.observer, rs[i], vis_y[i]);
    }
    for (const Vec3& a : ancestors) {
      SplitDomain<T> d;
      for (std::size_t i = 0; i < rs.size(); ++i)
        if (!vis_y[i].empty()) add(d, rs[i], visible(rs[i], a, x, vis_y[i]));
      res.ancestors.push_back(std::move(d));
    }
    return res;
  }

 private:
  struct Receiver {
    std::size_t t = 0;
    PlaneFrame<T> f;
    std::vector<Pt2<T>> ring;
    std::vector<P3<T>> ring3;
    P3<T> centroid;
  };
  struct Half {
    P3<T> n, o;
    T eval(const P3<T>& q) const { return dot3(n, sub3(q, o)); }
  };

  static T area2(const std::vector<Pt2<T>>& r) { return ring_area2(r); }
  std::array<P3<T>, 3> local(std::size_t t, const Vec3& x) const {
    std::array<P3<T>, 3> r;
    for (int v = 0; v < 3; ++v)
      for (int m = 0; m < 3; ++m) r[v][m] = T(tris_[t][v][m]) - T(x[m]);
    return r;
  }
  static std::vector<P3<T>> clip3(const std::vector<P3<T>>& poly, const Half& h) {
    std::vector<P3<T>> out;
    const std::size_t n = poly.size();
    std::vector<T> f(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = h.eval(poly[i]);
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t j = (i + 1) % n;
      if (f[i] >= T(0)) out.push_back(poly[i]);
      if ((f[i] > T(0) && f[j] < T(0)) || (f[i] < T(0) && f[j] > T(0))) {
        T s = f[i] / (f[i] - f[j]);
        P3<T> p;
        for (int m = 0; m < 3; ++m) p[m] = poly[i][m] + s * (poly[j][m] - poly[i][m]);
        out.push_back(p);
      }
    }
    return out;
  }

  // Receiver pieces `pieces` minus the shadows cast from viewpoint v (scene units).
  std::vector<std::vector<Pt2<T>>> visible(const Receiver& r, const Vec3& vd, const Vec3& x,
                                           std::vector<std::vector<Pt2<T>>> pieces) const {
    const P3<T> v = {T(vd[0]) - T(x[0]), T(vd[1]) - T(x[1]), T(vd[2]) - T(x[2])};
    const T sv = r.f.side(v);
    if (sv == T(0)) return {};  // edge-on
    std::vector<Half> planes;
    const std::size_t n = r.ring3.size();
    for (std::size_t e = 0; e < n; ++e) {
      Half h{cross3(sub3(r.ring3[e], v), sub3(r.ring3[(e + 1) % n], v)), v};
      if (h.eval(r.centroid) < T(0)) h.n = {-h.n[0], -h.n[1], -h.n[2]};
      planes.push_back(h);
    }
    const Half base{sv > T(0) ? r.f.N : P3<T>{-r.f.N[0], -r.f.N[1], -r.f.N[2]}, r.f.A};
    Vec3 lo = vd, hi = vd;
    for (const auto& p : r.ring3)
      for (int m = 0; m < 3; ++m) {
        double c = double(to_double(p[m])) + x[m];
        lo[m] = std::min(lo[m], c);
        hi[m] = std::max(hi[m], c);
      }
    for (int m = 0; m < 3; ++m) {  // widen: the bounds above are rounded
      double w = 1e-9 * (std::fabs(lo[m]) + std::fabs(hi[m]) + (hi[m] - lo[m])) + 1e-300;
      lo[m] -= w;
      hi[m] += w;
    }
    for (std::size_t o : candidates_(lo, hi)) {
      if (o == r.t) continue;
      const auto ot = local(o, x);
      const P3<T> on = cross3(sub3(ot[1], ot[0]), sub3(ot[2], ot[0]));
      if (on[0] == T(0) && on[1] == T(0) && on[2] == T(0)) continue;
      if (on[0] * (v[0] - ot[0][0]) + on[1] * (v[1] - ot[0][1]) + on[2] * (v[2] - ot[0][2]) == T(0)) continue;
      const T b0 = base.eval(ot[0]), b1 = base.eval(ot[1]), b2 = base.eval(ot[2]);
      if (b0 == T(0) && b1 == T(0) && b2 == T(0)) continue;
      if (b0 < T(0) && b1 < T(0) && b2 < T(0)) continue;
      std::vector<P3<T>> poly = clip3({ot[0], ot[1], ot[2]}, base);
      for (const auto& h : planes) {
        if (poly.size() < 3) break;
        poly = clip3(poly, h);
      }
      if (poly.size() < 3) continue;
      std::vector<Pt2<T>> sh;
      for (const auto& q : poly) {
        const T ratio = sv / (sv - r.f.side(q));
        sh.push_back({v[r.f.i] + (q[r.f.i] - v[r.f.i]) * ratio, v[r.f.j] + (q[r.f.j] - v[r.f.j]) * ratio});
      }
      // The exact shadow is convex; in double its rounded vertices may not be. Taking the
      // convex hull changes nothing in exact arithmetic and keeps the splitting well defined.
      sh = convex_hull(std::move(sh));
      if (sh.size() < 3 || !(area2(sh) > T(0))) continue;
      pieces = subtract(pieces, sh);
      if (pieces.empty()) break;
    }
    return pieces;
  }

  // Convex pieces minus a convex ccw polygon, within the piece budget.
  std::vector<std::vector<Pt2<T>>> subtract(const std::vector<std::vector<Pt2<T>>>& pieces,
                                            const std::vector<Pt2<T>>& s) const {
    std::vector<std::vector<Pt2<T>>> out;
    for (const auto& p : pieces) {
      split_convex(p, s, out);
      if (out.size() > max_pieces_) throw SplitBudgetExceeded();
    }
    return out;
  }

  static double to_double(const T& v) {
    if constexpr (std::is_same_v<T, double>)
      return v;
    else
      return v.get_d();
  }

  const std::vector<Triangle>& tris_;
  std::function<std::vector<std::size_t>(const Vec3&, const Vec3&)> candidates_;
  std::size_t max_pieces_;
};

}  // namespace vkd
