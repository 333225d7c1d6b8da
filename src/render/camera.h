// camera.h: primary rays of the pinhole camera, one through each pixel centre (row 0 at the top).
#pragma once
#include <cmath>

#include "render/render_case.h"

namespace vkd::render {

inline Vec3 normalized(const Vec3& v) { return (1.0 / std::sqrt(dot(v, v))) * v; }

/// The unit direction of the ray through pixel (px, py); origin cam.position.
inline Vec3 camera_direction(const Camera& cam, int px, int py) {
  const Vec3 f = normalized(cam.look_at - cam.position);
  const Vec3 r = normalized(cross(f, cam.up));
  const Vec3 u = cross(r, f);
  const double t = std::tan(0.5 * cam.fov_deg * M_PI / 180.0);
  const double aspect = double(cam.width) / double(cam.height);
  const double sx = (2.0 * (px + 0.5) / cam.width - 1.0) * t * aspect;
  const double sy = (1.0 - 2.0 * (py + 0.5) / cam.height) * t;
  return normalized(f + sx * r + sy * u);
}

}  // namespace vkd::render
