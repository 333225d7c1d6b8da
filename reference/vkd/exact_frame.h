// exact_frame.h: the exact plane frame of a scene triangle, from its double vertices by integer
// arithmetic. No CGAL type.
#pragma once
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "vkd/geometry.h"
#include "vkd/plane_frame.h"

namespace vkd::exact_detail {

/// The frame that PlaneFrame<mpq_class>::init gives on the rationals of triangle t's vertices
/// (the very same canonical numbers: A = t[0], N = (t[1] - t[0]) x (t[2] - t[0]), k, i, j, and
/// alpha = -N_i / N_k, beta = -N_j / N_k, gamma = N . A / N_k), computed on integers: with 2^E the
/// smallest unit in the last place among the nine coordinates, every coordinate is an integer
/// times 2^E, N an integer cross product times 2^2E, and each quotient is reduced once (one gcd),
/// where rational arithmetic reduces every intermediate sum and product. The integers live in a
/// per-thread scratch that keeps its limbs from one triangle to the next (no allocation). False,
/// like init, when the triangle is degenerate (N = 0). Exact throughout.
inline bool exact_frame(const Triangle& t, PlaneFrame<mpq_class>& f) {
  struct Scratch {
    mpz_class p[3][3], d1[3], d2[3], n[3], dot;
  };
  thread_local Scratch s;
  long E = 0;  // the smallest exponent of a last place among the nonzero coordinates (0 if none)
  bool any = false;
  for (const Vec3& v : t)
    for (double c : v)
      if (c != 0) {
        int x;
        std::frexp(c, &x);
        const long ulp = long(x) - 53;
        E = any ? std::min(E, ulp) : ulp;
        any = true;
      }
  for (int v = 0; v < 3; ++v)
    for (int m = 0; m < 3; ++m) {
      mpz_class& z = s.p[v][m];
      const double c = t[std::size_t(v)][std::size_t(m)];
      if (c == 0) {
        z = 0;
        continue;
      }
      int x;
      const double fr = std::frexp(c, &x);  // c = fr 2^x, 0.5 <= |fr| < 1: fr 2^53 is an integer
      mpz_set_d(z.get_mpz_t(), std::ldexp(fr, 53));
      mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), mp_bitcnt_t(long(x) - 53 - E));
    }
  for (int m = 0; m < 3; ++m) {
    mpz_sub(s.d1[m].get_mpz_t(), s.p[1][m].get_mpz_t(), s.p[0][m].get_mpz_t());
    mpz_sub(s.d2[m].get_mpz_t(), s.p[2][m].get_mpz_t(), s.p[0][m].get_mpz_t());
  }
  for (int m = 0; m < 3; ++m) {  // n = d1 x d2
    const int a = (m + 1) % 3, b = (m + 2) % 3;
    mpz_mul(s.n[m].get_mpz_t(), s.d1[a].get_mpz_t(), s.d2[b].get_mpz_t());
    mpz_submul(s.n[m].get_mpz_t(), s.d1[b].get_mpz_t(), s.d2[a].get_mpz_t());
  }
  // q 2^e, canonical (mpq's exponent functions cancel the powers of two).
  auto times_pow2 = [](mpq_class& q, long e) {
    if (e > 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), mp_bitcnt_t(e));
    if (e < 0) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), mp_bitcnt_t(-e));
  };
  for (int m = 0; m < 3; ++m) {
    mpq_set_d(f.A[m].get_mpq_t(), t[0][std::size_t(m)]);
    mpq_set_z(f.N[m].get_mpq_t(), s.n[m].get_mpz_t());  // N = n 2^2E
    times_pow2(f.N[m], 2 * E);
  }
  f.k = 0;  // the first largest |N_m|, as init (the common factor 2^2E changes no comparison)
  for (int m = 1; m < 3; ++m)
    if (mpz_cmpabs(s.n[m].get_mpz_t(), s.n[f.k].get_mpz_t()) > 0) f.k = m;
  if (s.n[f.k] == 0) return false;
  f.i = (f.k + 1) % 3;
  f.j = (f.k + 2) % 3;
  auto quotient_of = [&](mpq_class& q, const mpz_class& num, const mpz_class& den, bool negate, long e) {
    mpz_class& qn = q.get_num();
    if (negate) mpz_neg(qn.get_mpz_t(), num.get_mpz_t());
    else qn = num;
    q.get_den() = den;
    q.canonicalize();  // sign and gcd
    times_pow2(q, e);
  };
  quotient_of(f.alpha, s.n[f.i], s.n[f.k], true, 0);  // -N_i / N_k: the scales cancel
  quotient_of(f.beta, s.n[f.j], s.n[f.k], true, 0);
  // gamma = N . A / N_k = (n 2^2E . p0 2^E) / (n_k 2^2E) = (n . p0) / n_k 2^E
  mpz_mul(s.dot.get_mpz_t(), s.n[0].get_mpz_t(), s.p[0][0].get_mpz_t());
  mpz_addmul(s.dot.get_mpz_t(), s.n[1].get_mpz_t(), s.p[0][1].get_mpz_t());
  mpz_addmul(s.dot.get_mpz_t(), s.n[2].get_mpz_t(), s.p[0][2].get_mpz_t());
  quotient_of(f.gamma, s.dot, s.n[f.k], false, E);
  return true;
}

}  // namespace vkd::exact_detail
