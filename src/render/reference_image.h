// reference_image.h: the irradiance a photon estimate is compared with. Either the closed form for
// point lights and direct light only, E = sum P cos(theta) / (4 pi r^2) V(light, x) with exact
// visibility, or a path tracer (Embree) with next-event estimation: one-sample estimates of
// E(x) = D(x) + rho(z1) E(z1), z1 cosine-sampled from x, Russian roulette q = min(rho, 0.9).
#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "fast/embree_scene.h"
#include "render/light_sampler.h"
#include "render/render_case.h"
#include "vkd/exact_domains.h"

namespace vkd::render {

/// Which light a comparison covers: all of it, only straight from the lights (photons of depth 0),
/// or only light reflected at least once (photons of depth >= 1).
enum class LightMode { All, Direct, Indirect };
constexpr std::array<std::pair<const char*, LightMode>, 3> kLightModeNames = {
    {{"all", LightMode::All}, {"direct", LightMode::Direct}, {"indirect", LightMode::Indirect}}};

/// A surface point seen by a camera pixel: x on triangle tri, unit normal n facing the camera.
struct SurfacePoint {
  bool hit = false;
  std::size_t tri = 0;
  Vec3 x{}, n{};
};

/// The closed form (point lights only; area lights are not allowed: throws InputError).
double analytic_direct_irradiance(const ExactReference& ref, const RenderCase& rc, const SurfacePoint& s);

/// Path-traced irradiance at s: the mean of `samples` paths keyed by (seed, pixel, sample).
double path_traced_irradiance(const std::vector<Triangle>& tris, const fast::EmbreeScene& rays, const RenderCase& rc,
                              const LightSampler& lights, const SurfacePoint& s, LightMode mode, int samples,
                              std::uint64_t seed, std::uint64_t pixel);

}  // namespace vkd::render
