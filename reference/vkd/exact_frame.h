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

/// The integers behind exact_frame's result: N = n 2^2E, A = p0 2^E for the integer vector p0,
/// and dot = n . p0 (so alpha = -n_i / n_k, beta = -n_j / n_k, gamma = dot 2^E / n_k).
struct FrameIntegers {
  mpz_class n[3], dot;
  long E = 0;
};

/// The frame that PlaneFrame<mpq_class>::init gives on the rationals of triangle t's vertices
/// (the very same canonical numbers: A = t[0], N = (t[1] - t[0]) x (t[2] - t[0]), k, i, j, and
/// alpha = -N_i / N_k, beta = -N_j / N_k, gamma = N . A / N_k), computed on integers: with 2^E the
/// smallest unit in the last place among the nine coordinates, every coordinate is an integer
/// times 2^E, N an integer cross product times 2^2E, and each quotient is reduced once (one gcd),
/// where rational arithmetic reduces every intermediate sum and product. The integers live in a
/// per-thread scratch that keeps its limbs from one triangle to the next (no allocation). False,
/// like init, when the triangle is degenerate (N = 0). `ints`, when given, receives the integers
/// behind the frame (for exact_lift). Exact throughout.
inline bool exact_frame(const Triangle& t, PlaneFrame<mpq_class>& f, FrameIntegers* ints = nullptr) {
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
  if (ints) {
    for (int m = 0; m < 3; ++m) ints->n[m] = s.n[m];
    ints->dot = s.dot;
    ints->E = E;
  }
  return true;
}

/// f.lift(q), the very same canonical rationals, for a frame made by exact_frame with `ints` and a
/// point whose coordinates have power-of-two denominators (doubles, sums of doubles): the lifted
/// coordinate alpha a + beta b + gamma = (-n_i a - n_j b + dot 2^E) / n_k in integers at a common
/// power of two, reduced once, where rational arithmetic reduces every product and sum. Other
/// points go to f.lift. Exact throughout.
inline std::array<mpq_class, 3> exact_lift(const PlaneFrame<mpq_class>& f, const FrameIntegers& ints, const Pt2<mpq_class>& q) {
  if (mpz_popcount(q[0].get_den_mpz_t()) != 1 || mpz_popcount(q[1].get_den_mpz_t()) != 1) return f.lift(q);
  thread_local mpz_class t;
  std::array<mpq_class, 3> p;
  p[std::size_t(f.i)] = q[0];
  p[std::size_t(f.j)] = q[1];
  const long ea = long(mpz_scan1(q[0].get_den_mpz_t(), 0)), eb = long(mpz_scan1(q[1].get_den_mpz_t(), 0));
  const long e = std::max({ea, eb, -ints.E, 0L});
  mpq_class& k = p[std::size_t(f.k)];
  mpz_ptr num = mpq_numref(k.get_mpq_t()), den = mpq_denref(k.get_mpq_t());
  mpz_mul_2exp(num, ints.dot.get_mpz_t(), mp_bitcnt_t(ints.E + e));  // dot 2^(E + e)
  mpz_mul(t.get_mpz_t(), ints.n[f.i].get_mpz_t(), q[0].get_num_mpz_t());
  mpz_mul_2exp(t.get_mpz_t(), t.get_mpz_t(), mp_bitcnt_t(e - ea));
  mpz_sub(num, num, t.get_mpz_t());  // - n_i a 2^e
  mpz_mul(t.get_mpz_t(), ints.n[f.j].get_mpz_t(), q[1].get_num_mpz_t());
  mpz_mul_2exp(t.get_mpz_t(), t.get_mpz_t(), mp_bitcnt_t(e - eb));
  mpz_sub(num, num, t.get_mpz_t());  // - n_j b 2^e
  mpz_mul_2exp(den, ints.n[f.k].get_mpz_t(), mp_bitcnt_t(e));  // n_k 2^e
  k.canonicalize();  // the sign to the numerator, one gcd
  return p;
}

}  // namespace vkd::exact_detail
