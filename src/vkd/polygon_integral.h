// polygon_integral.h: closed-form integral of the Epanechnikov product kernel over planar polygons.
//
// Templated on the number type T: `mpq_class` gives the exact rational value (the reference path),
// `double` gives the fast closed-form estimator. One algorithm, two number types, tested against
// each other. No square root is taken here: the caller multiplies by the area element.
#pragma once
#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace vkd {

/// An affine function of the simplex parameters (s, t): value c[0] + c[1] s + c[2] t.
template <class T>
using Affine2 = std::array<T, 3>;

/// Integral over the unit simplex {s, t >= 0, s + t <= 1} of prod_m (1 - L_m(s, t)^2), m = 0..2,
/// where L_m gives the kernel coordinate u_m along the simplex. Degree-6 polynomial, integrated
/// monomial by monomial with  int s^i t^j = i! j! / (i + j + 2)!. Exact when T is exact.
template <class T>
T simplex_kernel_integral(const std::array<Affine2<T>, 3>& L) {
  // q_m = 1 - (a + b s + c t)^2 as coefficients over s^i t^j, i + j <= 2.
  using Poly = std::array<std::array<T, 7>, 7>;
  auto zero = [] { return Poly{}; };  // value-initialized: 0 for every number type used here
  static const T kZero(0);
  auto quad = [&](const Affine2<T>& l) {
    Poly q = zero();
    const T &a = l[0], &b = l[1], &c = l[2];
    q[0][0] = (T(1) - a) * (T(1) + a);  // = 1 - a^2; no cancellation next to a box face (|a| ~ 1)
    q[1][0] = T(-2) * a * b;
    q[0][1] = T(-2) * a * c;
    q[2][0] = -(b * b);
    q[1][1] = T(-2) * b * c;
    q[0][2] = -(c * c);
    return q;
  };
  auto mul = [&](const Poly& p, int dp, const Poly& q, int dq) {
    Poly r = zero();
    for (int i = 0; i <= dp; ++i)
      for (int j = 0; i + j <= dp; ++j) {
        if (p[i][j] == kZero) continue;
        for (int k = 0; k <= dq; ++k)
          for (int l = 0; k + l <= dq; ++l) r[i + k][j + l] += p[i][j] * q[k][l];
      }
    return r;
  };
  Poly p = mul(mul(quad(L[0]), 2, quad(L[1]), 2), 4, quad(L[2]), 2);
  // The monomial weights i! j! / (i + j + 2)!, computed once per number type (the same
  // operations as on every call before: identical values, enclosures and roundings).
  static const std::array<std::array<T, 7>, 7> W = [] {
    std::array<long, 9> f{};
    f[0] = 1;
    for (int n = 1; n < 9; ++n) f[n] = f[n - 1] * n;
    std::array<std::array<T, 7>, 7> w{};
    for (int i = 0; i <= 6; ++i)
      for (int j = 0; i + j <= 6; ++j) {
        w[i][j] = T(f[i] * f[j]);
        w[i][j] /= T(f[i + j + 2]);
      }
    return w;
  }();
  T sum(0);
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; i + j <= 6; ++j) {
      if (p[i][j] == kZero) continue;
      sum += p[i][j] * W[i][j];
    }
  return sum;
}

/// A 2-D point in a plane's projection coordinates (two of the three scene axes).
template <class T>
using Pt2 = std::array<T, 2>;

template <class T>
T cross2(const Pt2<T>& o, const Pt2<T>& a, const Pt2<T>& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/// Accumulated integrals of one polygon, before the area element: `kernel` is the integral of
/// prod(1 - u_m^2) (without (3/4)^3) and `area` the area, both in projection coordinates.
template <class T>
struct RingIntegral {
  T kernel{0};
  T area{0};
};

/// Adds the signed integral over a closed ring (counter-clockwise positive) by a fan from `o` (a
/// reference to the ring's first vertex when the fan starts there: see the skip below).
/// `to_u(p)` maps a projection point to its kernel coordinates u (3 values, affine in p).
/// Summing the rings of a polygon with holes (outer ccw, holes cw) gives the polygon's integral.
template <class T, class ToU>
void add_ring(RingIntegral<T>& acc, const std::vector<Pt2<T>>& ring, const Pt2<T>& o, const ToU& to_u) {
  const std::size_t n = ring.size();
  if (n < 3) return;
  const std::array<T, 3> uo = to_u(o);
  for (std::size_t e = 0; e < n; ++e) {
    const Pt2<T>& a = ring[e];
    const Pt2<T>& b = ring[(e + 1) % n];
    // A fan triangle with o itself (the very object: `o` is the ring's first vertex) as one more
    // corner, the outer ring's two edges at o, has no area: skipped before any arithmetic. Exact
    // types and doubles would find det = 0 anyway; an enclosure (DDInterval) would not, since o - o
    // has a nonzero radius there, and would integrate two empty simplices per ring, with their
    // radii. By identity, not by value: two different points may have equal enclosures, and the
    // thin simplex between them still counts.
    if (&a == &o || &b == &o) continue;
    T det = cross2(o, a, b);
    if (det == T(0)) continue;
    const std::array<T, 3> ua = to_u(a), ub = to_u(b);
    std::array<Affine2<T>, 3> L;
    for (int m = 0; m < 3; ++m) L[m] = {uo[m], ua[m] - uo[m], ub[m] - uo[m]};
    acc.kernel += det * simplex_kernel_integral(L);
    acc.area += det / T(2);
  }
}

/// Clips a convex polygon by the half-plane f(p) = c0 p0 + c1 p1 + c2 >= 0 (Sutherland-Hodgman).
/// Exact when T is exact; intersection points are constructed, never snapped.
template <class T>
std::vector<Pt2<T>> clip_halfplane(const std::vector<Pt2<T>>& poly, const std::array<T, 3>& c) {
  std::vector<Pt2<T>> out;
  const std::size_t n = poly.size();
  if (n == 0) return out;
  // The values of f at the vertices: for plain floating-point types (trivially destructible) on
  // the stack when the polygon is small (the usual case), else in a vector.
  constexpr std::size_t kStack = std::is_trivially_destructible_v<T> ? 12 : 0;
  std::array<T, kStack> fs{};
  std::vector<T> fh(n > kStack ? n : 0);
  T* f = n > kStack ? fh.data() : fs.data();
  for (std::size_t i = 0; i < n; ++i) f[i] = c[0] * poly[i][0] + c[1] * poly[i][1] + c[2];
  out.reserve(n + 1);
  // Consecutive duplicates are dropped as they come (a vertex on the clip line is emitted once by
  // construction, but an input with repeated vertices keeps them), and the closing ones at the end.
  auto fresh = [&](const Pt2<T>& p) { return out.empty() || out.back() != p; };
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t j = (i + 1) % n;
    if (f[i] >= T(0) && fresh(poly[i])) out.push_back(poly[i]);
    if ((f[i] > T(0) && f[j] < T(0)) || (f[i] < T(0) && f[j] > T(0))) {
      T t = f[i] / (f[i] - f[j]);
      Pt2<T> q{poly[i][0] + t * (poly[j][0] - poly[i][0]), poly[i][1] + t * (poly[j][1] - poly[i][1])};
      if (fresh(q)) out.push_back(std::move(q));
    }
  }
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

}  // namespace vkd
