// exact_frame.h: the exact plane frame of a scene triangle, from its double vertices by integer
// (dyadic) arithmetic. No CGAL type.
#pragma once
#include <gmpxx.h>

#include <array>

#include "vkd/geometry.h"
#include "vkd/line_plane.h"  // Dyadic, quotient
#include "vkd/plane_frame.h"

namespace vkd::exact_detail {

/// d as a canonical rational (m 2^e with the powers of two cancelled).
inline mpq_class rational(const Dyadic& d) {
  mpq_class q(d.m);
  if (d.e > 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), mp_bitcnt_t(d.e));
  if (d.e < 0) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), mp_bitcnt_t(-d.e));
  return q;
}

/// The frame that PlaneFrame<mpq_class>::init gives on the rationals of triangle t's vertices
/// (the very same canonical numbers: A = t[0], N = (t[1] - t[0]) x (t[2] - t[0]), k, i, j, and
/// alpha = -N_i / N_k, beta = -N_j / N_k, gamma = N . A / N_k), computed on dyadic integers: the
/// differences and products of doubles are exact integers times powers of two, and each quotient
/// is reduced once (quotient: one gcd), where rational arithmetic reduces every intermediate
/// sum and product. False, like init, when the triangle is degenerate (N = 0). Exact throughout.
inline bool exact_frame(const Triangle& t, PlaneFrame<mpq_class>& f) {
  auto dy = [](const Vec3& p) { return std::array<Dyadic, 3>{Dyadic(p[0]), Dyadic(p[1]), Dyadic(p[2])}; };
  const std::array<Dyadic, 3> a = dy(t[0]);
  const std::array<Dyadic, 3> n = cross3(sub3(dy(t[1]), a), sub3(dy(t[2]), a));
  for (int m = 0; m < 3; ++m) {
    f.A[m] = t[0][m];
    f.N[m] = rational(n[m]);
  }
  f.k = 0;
  for (int m = 1; m < 3; ++m)
    if (cmp(abs(f.N[m]), abs(f.N[f.k])) > 0) f.k = m;  // the first largest |N_m|, as init
  if (n[f.k].m == 0) return false;
  f.i = (f.k + 1) % 3;
  f.j = (f.k + 2) % 3;
  f.alpha = quotient(-n[f.i], n[f.k]);
  f.beta = quotient(-n[f.j], n[f.k]);
  f.gamma = quotient(n[0] * a[0] + n[1] * a[1] + n[2] * a[2], n[f.k]);
  return true;
}

}  // namespace vkd::exact_detail
