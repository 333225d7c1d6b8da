// photon_tracer.h: photons traced from the lights through Lambertian bounces with Russian
// roulette, on the Embree scene. Each photon path is a pure function of (seed, iteration, path
// index): counter-based random numbers, paths written to their own slot, concatenated in path
// order, so the photon map does not depend on the number of threads.
#pragma once
#include <cstdint>
#include <vector>

#include "fast/embree_scene.h"
#include "render/render_case.h"
#include "vkd/photon_map.h"

namespace vkd::render {

struct TraceSettings {
  long paths = 10000;           ///< light paths emitted
  std::uint64_t seed = 0;
  std::uint64_t iteration = 0;  ///< progressive photon mapping pass (separates the random streams)
  int max_bounces = 64;         ///< hard cap on stored photons per path (Russian roulette ends paths first)
  int min_depth = 0, max_depth = 64;  ///< store photons whose bounce index (0 = straight from a light) is in range
};

struct TraceResult {
  std::vector<Photon> photons;
  std::vector<int> depth;         ///< bounce index of each stored photon (0: direct)
  double emitted = 0;             ///< total emitted power (W); each path carries emitted / paths
  std::vector<double> bounce_sum; ///< per bounce index: total power of the photons there (stored or not)
  std::vector<double> bounce_sq;  ///< per bounce index: sum over paths of the squared power there
  long escaped = 0;               ///< paths that left the scene
};

/// Emission: a light is chosen with probability proportional to its power (point: P; area: pi Le A);
/// point lights emit uniformly over the sphere, area lights uniformly over the triangle and
/// cosine-weighted on the side of the geometric normal; every path starts with emitted / paths.
/// At a hit on triangle t a photon is recorded with its incident direction and its ancestor (the previous vertex: the light
/// sample point for depth 0), then the path survives with q = min(albedo_t, 0.9), its power
/// multiplied by albedo_t / q, and continues in a cosine-weighted direction on the side it came from.
/// Expected power at bounce k in a closed box of albedo rho: emitted rho^k.
TraceResult trace_photons(const std::vector<Triangle>& tris, const fast::EmbreeScene& rays, const RenderCase& rc,
                          const TraceSettings& s);

/// Total emitted power of the case's lights (W).
double emitted_power(const std::vector<Triangle>& tris, const RenderCase& rc);

}  // namespace vkd::render
