// photon.h: a stored photon of a photon map.
#pragma once
#include <cstddef>

#include "vkd/geometry.h"

namespace vkd {

/// A stored photon: position p (scene units), ancestor (the previous vertex of its light path),
/// power (watts) and the index of the scene triangle it lies on (0-based, after fan triangulation);
/// `incident`: the unit direction it travelled in when it arrived (set by vkd render's tracer; zero
/// for photons read from a file, where it is p - ancestor up to length). `ancestor_tri`: the scene
/// triangle the ancestor lies on, when known (vkd render's tracer: the previous hit or the area
/// light's triangle); kNoTriangle for a point light and for photons read from a file.
inline constexpr std::size_t kNoTriangle = std::size_t(-1);
struct Photon {
  Vec3 p{}, ancestor{};
  double power = 0;
  std::size_t tri = 0;
  Vec3 incident{};
  std::size_t ancestor_tri = kNoTriangle;
};

}  // namespace vkd
