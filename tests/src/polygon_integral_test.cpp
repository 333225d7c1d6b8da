#include "vkd/polygon_integral.h"

#include <catch2/catch.hpp>
#include <gmpxx.h>

#include <random>

#include "vkd/closed_form.h"
#include "vkd/plane_frame.h"

using namespace vkd;

TEST_CASE("simplex integral of constants and monomials", "[polygon_integral]") {
  // L = 0: integrand 1, simplex area 1/2.
  std::array<Affine2<mpq_class>, 3> L;
  for (auto& l : L) l = {0, 0, 0};
  REQUIRE(simplex_kernel_integral(L) == mpq_class(1, 2));
  // L_0 = s: int (1 - s^2) = 1/2 - 2!/4! = 1/2 - 1/12.
  L[0] = {0, 1, 0};
  REQUIRE(simplex_kernel_integral(L) == mpq_class(5, 12));
  // L_0 = s, L_1 = t: int (1-s^2)(1-t^2) = 1/2 - 1/12 - 1/12 + 2!2!/6! = 1/3 + 1/180.
  L[1] = {0, 0, 1};
  REQUIRE(simplex_kernel_integral(L) == mpq_class(1, 3) + mpq_class(1, 180));
}

TEST_CASE("double and exact instantiations agree on random triangles", "[polygon_integral]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int it = 0; it < 200; ++it) {
    std::array<Affine2<double>, 3> Ld;
    std::array<Affine2<mpq_class>, 3> Lq;
    for (int m = 0; m < 3; ++m)
      for (int c = 0; c < 3; ++c) {
        Ld[m][c] = U(rng);
        Lq[m][c] = Ld[m][c];
      }
    double d = simplex_kernel_integral(Ld);
    double q = simplex_kernel_integral(Lq).get_d();
    CAPTURE(it, d, q);
    REQUIRE(std::fabs(d - q) <= 1e-13 * (1 + std::fabs(q)));
  }
}

TEST_CASE("closed-form full: plane through the box gives (3/4) hx hy (1 - (d/hz)^2)", "[closed_form]") {
  const KernelBox k{{0.5, 0.25, 0.125}};
  for (double d : {0.0, 0.0625, -0.1}) {
    std::vector<Triangle> tris = {{{{-4, -4, d}, {4, -4, d}, {4, 4, d}}}, {{{-4, -4, d}, {4, 4, d}, {-4, 4, d}}}};
    ClosedForm r = closed_form_full(tris, k, {0, 0, 0});
    double want = 0.75 * 0.5 * 0.25 * (1 - (d / 0.125) * (d / 0.125));
    CAPTURE(d, r.full, want);
    REQUIRE(std::fabs(r.full - want) <= 1e-15 * want);
    REQUIRE(std::fabs(r.area - 4 * 0.5 * 0.25) <= 1e-15);
  }
}
