// kernel.h: the Epanechnikov product kernel on the box B(x) = x + [-hx,hx] x [-hy,hy] x [-hz,hz].
#pragma once
#include "vkd/geometry.h"

namespace vkd {

/// Kernel half-widths h = (hx, hy, hz), scene units, each finite and > 0.
struct KernelBox {
  Vec3 h{0, 0, 0};
};

/// K(u) = (3/4)^3 (1-u1^2)(1-u2^2)(1-u3^2) for |uk| <= 1, else 0, at u = H^-1 (p - x). Unitless.
inline double kernel_value(const KernelBox& k, const Vec3& x, const Vec3& p) {
  double r = 27.0 / 64.0;
  for (int m = 0; m < 3; ++m) {
    double u = (p[m] - x[m]) / k.h[m];
    if (!(std::fabs(u) <= 1)) return 0;
    r *= (1 - u) * (1 + u);
  }
  return r;
}

}  // namespace vkd
