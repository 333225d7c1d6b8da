// render_case.h: what `vkd render` reads from a case file beyond the scene and kernel: lights,
// Lambertian materials and the pinhole camera, with defaults that make a bare case renderable.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "vkd/case.h"

namespace vkd::render {

/// An isotropic point light: `power` watts at `position`.
struct PointLight {
  Vec3 position{};
  double power = 0;
};

/// An emitting scene triangle: constant radiance Le (W m^-2 sr^-1) leaving the side its geometric
/// normal (v1 - v0) x (v2 - v0) points to (one-sided Lambertian emitter).
struct AreaLight {
  std::size_t triangle = 0;
  double radiance = 0;
};

/// Pinhole camera; its position is the observer y of the estimator. fov: vertical, degrees.
struct Camera {
  Vec3 position{}, look_at{}, up{0, 0, 1};
  double fov_deg = 60;
  int width = 32, height = 24;
};

struct RenderCase {
  std::vector<PointLight> points;
  std::vector<AreaLight> areas;
  std::vector<double> albedo;  ///< per scene triangle, in [0, 1] (monochrome)
  Camera camera;
};

/// Reads "lights", "materials" and "camera" from the case file `c.path` (already loaded by
/// load_case). Syntax:
///   "lights": [{"type": "point", "position": [x,y,z], "power": W},
///              {"type": "area", "triangles": [i, ...] | "group": "name", "radiance": Le}]
///   "materials": {"default": 0.5, "groups": {"name": 0.7}, "triangles": {"12": 0.3, "20-31": 0.8}}
///   "camera": {"position": [..], "look_at": [..], "up": [..], "fov": deg, "resolution": [w, h]}
/// Defaults: no lights: one point light of 100 W at the centre of the scene's bounding box pushed
/// to 90% of its height; albedo 0.5; camera at the observer (else 1.5 bounding-box diagonals from
/// the centre, along -y and up), looking at the centre, z up (y up when looking straight along z), 60 degrees, 32 x 24. When both the
/// camera position and the observer are given they must be equal. Throws InputError naming the key.
RenderCase load_render_case(const Case& c);

/// Removes every triangle with the same vertex set as an earlier one from c.scene (and its group),
/// renumbering rc's albedos and area lights (an area light on a dropped copy moves to the kept
/// one, once). A duplicated face counts twice in every factor while photons and camera rays land
/// on one copy only, halving the estimate there (the Cornell box has two). Returns the count.
std::size_t drop_duplicated_triangles(Case& c, RenderCase& rc);

}  // namespace vkd::render
