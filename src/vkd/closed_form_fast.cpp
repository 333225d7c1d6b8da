// The fast path of the closed form (closed_form_fast.h): plain double with running error bounds.
//
// Error model: every double operation on values rounds with relative error at most U = 2^-53
// (round to nearest, no fma contraction: the default x86-64 target; no overflow or underflow,
// guarded: values at most 1e30, |N| in [1e-150, 1e150], and the kernel sums at least 1e-250, so
// that results in the subnormal range, whose absolute errors the relative model misses, are far
// below the slack kept). Each bound below is the first-order term with generous constants (1.01 for 1, 2.01 for
// 2, ...) whose slack also covers the rounding of the bound's own evaluation.
#include "vkd/closed_form_fast.h"

#include <algorithm>
#include <cmath>

#include "vkd/double_double.h"

namespace vkd {
namespace {

constexpr double U = 0x1p-53;

// Monomials lambda^alpha, |alpha| = 2 (6 of them, in the order quad() writes them) and |alpha| = 4.
constexpr int kE2[6][3] = {{2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};

struct Tables {
  int idx4[6][6];   // index of lambda^(e2[p] + e2[q]) among the 15 degree-4 monomials
  double w[15][6];  // (beta + gamma)! = prod_i (beta_i + gamma_i)! for beta of degree 4, gamma of degree 2
};

constexpr Tables make_tables() {
  Tables t{};
  int e4[15][3] = {};
  int n = 0;
  for (int i = 4; i >= 0; --i)
    for (int j = 4 - i; j >= 0; --j) {
      e4[n][0] = i;
      e4[n][1] = j;
      e4[n][2] = 4 - i - j;
      ++n;
    }
  for (int p = 0; p < 6; ++p)
    for (int q = 0; q < 6; ++q)
      for (int b = 0; b < 15; ++b)
        if (e4[b][0] == kE2[p][0] + kE2[q][0] && e4[b][1] == kE2[p][1] + kE2[q][1]) t.idx4[p][q] = b;
  constexpr double fact[7] = {1, 1, 2, 6, 24, 120, 720};
  for (int b = 0; b < 15; ++b)
    for (int g = 0; g < 6; ++g)
      t.w[b][g] = fact[e4[b][0] + kE2[g][0]] * fact[e4[b][1] + kE2[g][1]] * fact[e4[b][2] + kE2[g][2]];
  return t;
}
constexpr Tables kT = make_tables();

// 1 - u^2 on a triangle with vertex values a_i = 1 - u_i, b_i = 1 + u_i, as the quadratic form
// sum_{i<=j} Q lambda_i lambda_j (coefficients in kE2's order). Nonnegative when a, b are.
inline void quad(const double* a, const double* b, double* Q) {
  Q[0] = a[0] * b[0];
  Q[1] = a[1] * b[1];
  Q[2] = a[2] * b[2];
  Q[3] = a[0] * b[1] + a[1] * b[0];
  Q[4] = a[0] * b[2] + a[2] * b[0];
  Q[5] = a[1] * b[2] + a[2] * b[1];
}

// sum_alpha c_alpha alpha! for prod_m (1 - u_m^2) = sum_alpha c_alpha lambda^alpha: the integral
// over the triangle is 2 |tau| / 8! times this. a[m][i], b[m][i]: axis m at vertex i, all >= 0.
// Rounding: at most 31 roundings on any term's path (quad 2 + 2, the degree-4 product 1 + 3, the
// weights 1 + 5 after quad's 2, the outer sum 1 + 14), all terms nonnegative: relative error
// below gamma_31 < 32 U.
constexpr double kGammaG = 32 * U;
inline double gsum(const double (&a)[3][3], const double (&b)[3][3]) {
  double Q0[6], Q1[6], Q2[6];
  quad(a[0], b[0], Q0);
  quad(a[1], b[1], Q1);
  quad(a[2], b[2], Q2);
  double p[15] = {};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) p[kT.idx4[i][j]] += Q0[i] * Q1[j];
  double g = 0;
  for (int bb = 0; bb < 15; ++bb) {
    double s = 0;
    for (int q = 0; q < 6; ++q) s += Q2[q] * kT.w[bb][q];
    g += p[bb] * s;
  }
  return g;
}

// A polygon vertex in the triangle's barycentric space: v = (mu_1, mu_2, a_0, a_1, a_2, b_0, b_1,
// b_2), the affine functions' values at the computed point, and e their absolute error bounds
// against the same functions at the exact vertex (the exact clipped polygon's).
struct Vtx {
  double v[8], e[8];
};
constexpr int kMaxV = 12;  // 3 vertices, at most one more per clip (6 clips)

inline double up(double v, double e) { return (std::max(v, 0.0) + e) * (1 + 4 * U); }

}  // namespace

FastPiece fast_closed_form_piece(const Triangle& t, const KernelBox& k, const Vec3& x, double& factor, double& area) {
  factor = area = 0;
  // the values a = (h - P) / h, b = (h + P) / h at the vertices from the exact P = p - x
  Vtx V[kMaxV];
  bool inside = true, relative = true;  // no clipping; every value within 4U relative
  for (int m = 0; m < 3; ++m) {
    const double h = k.h[m], ih = 1 / h;
    for (int i = 0; i < 3; ++i) {
      const DD P = DD::two_sum(t[i][m], -x[m]);
      // h - P = s.hi + s.lo - P.lo exactly; one rounding in w, one in num, two in the scaling
      const DD s = DD::two_sum(h, -P.hi), s2 = DD::two_sum(h, P.hi);
      const double w = s.lo - P.lo, w2 = s2.lo + P.lo;
      const double a = (s.hi + w) * ih, b = (s2.hi + w2) * ih;
      const double ea = 3.01 * U * std::fabs(a) + 1.01 * U * std::fabs(w) * ih;
      const double eb = 3.01 * U * std::fabs(b) + 1.01 * U * std::fabs(w2) * ih;
      Vtx& q = V[i];
      q.v[2 + m] = a;
      q.e[2 + m] = ea;
      q.v[5 + m] = b;
      q.e[5 + m] = eb;
      inside = inside && a >= 0 && b >= 0;
      relative = relative && ea <= 4 * U * a && eb <= 4 * U * b;
      // no overflow in the degree-6 products (a triangle far larger than its box: double-double)
      if (!(std::fabs(a) <= 1e30 && std::fabs(b) <= 1e30)) return FastPiece::Undecided;
    }
  }
  // N = (B - A) x (C - A) from the once-rounded edges; |N| is the area element of barycentric space
  double e1[3], e2[3];
  for (int m = 0; m < 3; ++m) {
    e1[m] = t[1][m] - t[0][m];
    e2[m] = t[2][m] - t[0][m];
  }
  double N[3], eN = 0;
  for (int m = 0; m < 3; ++m) {
    const int i = (m + 1) % 3, j = (m + 2) % 3;
    const double p1 = e1[i] * e2[j], p2 = e1[j] * e2[i];
    N[m] = p1 - p2;
    // (edges' rounding 2U + product's U) on each product, then the difference; 2^-1070 covers
    // products in the subnormal range
    eN += 3.01 * U * (std::fabs(p1) + std::fabs(p2)) + 1.01 * U * std::fabs(N[m]) + 0x1p-1070;
  }
  const double nn = std::sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
  if (!(nn >= 1e-150 && nn <= 1e150)) return FastPiece::Undecided;
  const double rN = eN / nn + 2.6 * U;  // relative error of nn against the exact |N|
  constexpr double c = 27.0 / 64 / 40320;  // (3/4)^3 / 8! (rounded: one more U)
  if (inside && relative) {
    // the whole triangle, lambda's simplex (2 |tau| = 1): values within 4U, six per term
    double a[3][3], b[3][3];
    for (int m = 0; m < 3; ++m)
      for (int i = 0; i < 3; ++i) {
        a[m][i] = V[i].v[2 + m];
        b[m][i] = V[i].v[5 + m];
      }
    const double g = gsum(a, b);
    if (!(g >= 1e-250)) return FastPiece::Undecided;
    if (!(rN + 24.1 * U + kGammaG + 4 * U <= kFastClosedFormBound)) return FastPiece::Undecided;
    factor = c * nn * g;
    area = nn / 2;
    return FastPiece::Piece;
  }
  // Clip lambda's simplex by a_m >= 0, b_m >= 0 (Sutherland-Hodgman, certain signs only).
  for (int i = 0; i < 3; ++i) {
    V[i].v[0] = i == 1;
    V[i].v[1] = i == 2;
    V[i].e[0] = V[i].e[1] = 0;
  }
  int n = 3;
  Vtx W[kMaxV];
  Vtx* cur = V;
  Vtx* nxt = W;
  for (int q = 2; q < 8; ++q) {
    int cls[kMaxV];
    bool any_out = false, any_in = false;
    for (int i = 0; i < n; ++i) {
      const double f = cur[i].v[q], e = cur[i].e[q];
      if (f > e)
        cls[i] = 1;
      else if (f < -e)
        cls[i] = -1;
      else if (f == 0 && e == 0)
        cls[i] = 0;
      else
        return FastPiece::Undecided;
      any_out = any_out || cls[i] < 0;
      any_in = any_in || cls[i] > 0;
    }
    if (!any_out) continue;
    if (!any_in) return FastPiece::Empty;  // at most a segment on the face is left
    const int partner = q < 5 ? q + 3 : q - 3;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const int j = i + 1 == n ? 0 : i + 1;
      if (m + 2 > kMaxV) return FastPiece::Undecided;  // not reached: the exact polygon is convex
      if (cls[i] >= 0) nxt[m++] = cur[i];
      if (cls[i] * cls[j] < 0) {
        const Vtx& P = cls[i] > 0 ? cur[i] : cur[j];  // f_P > 0 > f_Q: from P towards Q
        const Vtx& Q = cls[i] > 0 ? cur[j] : cur[i];
        const double fx = P.v[q], fy = -Q.v[q], ex = P.e[q], ey = Q.e[q];
        const double S = fx + fy, tt = fx / S;
        const double et = 1.01 * (ex * fy + fx * ey) / (S * (S - ex - ey)) + 2.01 * U * tt;
        Vtx& r = nxt[m++];
        for (int z = 0; z < 8; ++z) {
          const double dv = Q.v[z] - P.v[z], pr = tt * dv, nv = P.v[z] + pr;
          r.v[z] = nv;
          r.e[z] = std::max(P.e[z], Q.e[z]) * (1 + 16 * U) + 1.01 * et * std::fabs(dv) + 2.01 * U * std::fabs(pr) +
                   1.01 * U * std::fabs(nv);
        }
        r.v[q] = 0;  // the exact vertex is on this face
        r.e[q] = 0;
        r.v[partner] = 2;
        r.e[partner] = 0;
      }
    }
    n = m;
    std::swap(cur, nxt);
  }
  if (n < 3) return FastPiece::Empty;
  // Fan from vertex 0: sum of 2|tau| G over the fan's triangles, each with its absolute bound.
  double S = 0, Sabs = 0, E = 0, Ad = 0, Aabs = 0, EA = 0;
  const Vtx& o = cur[0];
  for (int f = 1; f + 1 < n; ++f) {
    const Vtx& p = cur[f];
    const Vtx& q = cur[f + 1];
    const double dx1 = p.v[0] - o.v[0], dy1 = p.v[1] - o.v[1], dx2 = q.v[0] - o.v[0], dy2 = q.v[1] - o.v[1];
    const double Ex1 = 1.01 * U * std::fabs(dx1) + (p.e[0] + o.e[0]) * (1 + 4 * U);
    const double Ey1 = 1.01 * U * std::fabs(dy1) + (p.e[1] + o.e[1]) * (1 + 4 * U);
    const double Ex2 = 1.01 * U * std::fabs(dx2) + (q.e[0] + o.e[0]) * (1 + 4 * U);
    const double Ey2 = 1.01 * U * std::fabs(dy2) + (q.e[1] + o.e[1]) * (1 + 4 * U);
    const double p1 = dx1 * dy2, p2 = dy1 * dx2, det = p1 - p2;
    const double edet = (Ex1 * std::fabs(dy2) + std::fabs(dx1) * Ey2 + Ex1 * Ey2 + Ey1 * std::fabs(dx2) +
                         std::fabs(dy1) * Ex2 + Ey1 * Ex2) *
                            (1 + 8 * U) +
                        1.01 * U * (std::fabs(p1) + std::fabs(p2) + std::fabs(det));
    double a[3][3], b[3][3], au[3][3], bu[3][3];
    const Vtx* tri[3] = {&o, &p, &q};
    for (int m = 0; m < 3; ++m)
      for (int i = 0; i < 3; ++i) {
        const Vtx& vv = *tri[i];
        a[m][i] = std::max(vv.v[2 + m], 0.0);
        b[m][i] = std::max(vv.v[5 + m], 0.0);
        au[m][i] = up(vv.v[2 + m], vv.e[2 + m]);
        bu[m][i] = up(vv.v[5 + m], vv.e[5 + m]);
      }
    const double g = gsum(a, b), gu = gsum(au, bu);
    // |G(exact values) - g| <= (G(up) - G(values)) + rounding of both evaluations
    const double eg = (gu - g) * (1 + 2 * U) + 3.1 * kGammaG * gu;
    const double term = det * g;
    S += term;
    Sabs += std::fabs(term);
    E += edet * (g + eg) + std::fabs(det) * eg;
    Ad += det;
    Aabs += std::fabs(det);
    EA += edet;
  }
  // the sums' rounding (at most 8 terms), then the scalings (nn, the constant: 4U)
  E = E * (1 + 16 * U) + 8.1 * U * Sabs;
  EA = EA * (1 + 16 * U) + 8.1 * U * Aabs;
  if (!(S >= 1e-250 && Ad >= 1e-250)) return FastPiece::Undecided;
  if (!(E <= (kFastClosedFormBound - rN - 4 * U) * S && EA <= (kFastClosedFormBound - rN - 4 * U) * Ad))
    return FastPiece::Undecided;
  factor = c * nn * S;
  area = nn * Ad / 2;
  return FastPiece::Piece;
}

}  // namespace vkd
