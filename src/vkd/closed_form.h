// closed_form.h: the double-precision closed-form factor (no visibility): the `closed-form` method.
#pragma once
#include <vector>

#include "vkd/geometry.h"
#include "vkd/kernel.h"

namespace vkd {

struct ClosedForm {
  double full = 0;  ///< F of all triangles clipped to B(x)
  double area = 0;  ///< their area
};

/// The same algorithm as the exact reference (clip in a plane frame, integrate the degree-6
/// polynomial in closed form) in double precision, in coordinates local to x (p - x), so that
/// boxes far from the origin lose no more than the rounding of p - x.
/// \warning one square root per triangle (the area element); everything is rounded.
ClosedForm closed_form_full(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x);

}  // namespace vkd
