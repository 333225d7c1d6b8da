// test_util.h: helpers shared by vkd's tests (closed forms and exact comparisons).
#pragma once
#include <gmpxx.h>

#include <sstream>
#include <string>
#include <vector>

#include "vkd/exact_number.h"
#include "vkd/geometry.h"
#include "vkd/scene.h"

namespace vkd::test {

/// int_a^b (3/4)(1 - u^2) du, exactly, with a, b clamped to [-1, 1].
inline mpq_class epan1(mpq_class a, mpq_class b) {
  auto clamp = [](mpq_class v) { return v < -1 ? mpq_class(-1) : (v > 1 ? mpq_class(1) : v); };
  a = clamp(a);
  b = clamp(b);
  if (b <= a) return 0;
  return mpq_class(3, 4) * ((b - a) - (b * b * b - a * a * a) / 3);
}

/// 1-D kernel value (3/4)(1 - u^2) for |u| <= 1, else 0.
inline mpq_class epan0(const mpq_class& u) { return (u < -1 || u > 1) ? mpq_class(0) : mpq_class(3, 4) * (1 - u * u); }

/// F of the axis-aligned rectangle [x0,x1] x [y0,y1] in the plane z = c, for the box centred at x
/// with half-widths h (all exact): a product of one-dimensional integrals.
inline mpq_class rect_factor_z(const Vec3& x, const Vec3& h, double x0, double x1, double y0, double y1, double c) {
  mpq_class hx(h[0]), hy(h[1]), hz(h[2]);
  mpq_class ix = hx * epan1((mpq_class(x0) - x[0]) / hx, (mpq_class(x1) - x[0]) / hx);
  mpq_class iy = hy * epan1((mpq_class(y0) - x[1]) / hy, (mpq_class(y1) - x[1]) / hy);
  return ix * iy * epan0((mpq_class(c) - x[2]) / hz);
}

/// The SqrtSum of a rational.
inline SqrtSum rational(const mpq_class& q) {
  SqrtSum s;
  s.add(q, 1);
  return s;
}

/// A scene built triangle by triangle, with its triangles as text (to print on failure, CAPTURE).
struct SceneText {
  Scene scene;
  std::ostringstream text;
  SceneText() { text.precision(17); }
  void add(const Vec3& a, const Vec3& b, const Vec3& c) {
    scene.triangles.push_back({a, b, c});
    text << "[" << a[0] << "," << a[1] << "," << a[2] << "; " << b[0] << "," << b[1] << "," << b[2] << "; " << c[0]
         << "," << c[1] << "," << c[2] << "] ";
  }
  /// The floor z = 0 as a 4 x 4 grid of quads of side `side` centred at the origin (shared edges
  /// everywhere), each quad split along the diagonal that g() % 2 picks.
  template <class Rng>
  void floor_grid(Rng& g, double side) {
    for (int i = -2; i < 2; ++i)
      for (int j = -2; j < 2; ++j) {
        const double x0 = side * i, y0 = side * j, x1 = x0 + side, y1 = y0 + side;
        if (g() % 2) {
          add({x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0});
          add({x0, y0, 0}, {x1, y1, 0}, {x0, y1, 0});
        } else {
          add({x0, y0, 0}, {x1, y0, 0}, {x0, y1, 0});
          add({x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0});
        }
      }
  }
};

/// A scene of the given triangles.
inline Scene soup(std::vector<Triangle> t) {
  Scene s;
  s.triangles = std::move(t);
  return s;
}

/// The triangles of a followed by those of b.
inline std::vector<Triangle> cat(std::vector<Triangle> a, const std::vector<Triangle>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// Two axis-aligned triangles covering [x0,x1] x [y0,y1] at z = c.
inline std::vector<Triangle> rect_z(double x0, double x1, double y0, double y1, double c) {
  return {{{{x0, y0, c}, {x1, y0, c}, {x1, y1, c}}}, {{{x0, y0, c}, {x1, y1, c}, {x0, y1, c}}}};
}

}  // namespace vkd::test
