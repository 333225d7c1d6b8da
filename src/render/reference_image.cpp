#include "render/reference_image.h"

#include <algorithm>
#include <cmath>

#include "fast/counter_rng.h"
#include "render/camera.h"
#include "render/surface_point.h"
#include "vkd/error.h"

namespace vkd::render {

double analytic_direct_irradiance(const ExactReference& ref, const RenderCase& rc, const SurfacePoint& s) {
  if (!rc.areas.empty()) throw InputError("the analytic reference needs point lights only");
  double E = 0;
  for (const auto& l : rc.points) {
    const Vec3 d = l.position - s.x;
    const double r2 = dot(d, d);
    const double c = dot(s.n, d) / std::sqrt(r2);
    if (c > 0 && ref.visible(l.position, s.x, {s.tri})) E += l.power * c / (4 * M_PI * r2);
  }
  return E;
}

namespace {

// Direct irradiance at z (normal n facing the side the path is on), one area-light sample.
double direct(const fast::EmbreeScene& rays, const RenderCase& rc, const LightSampler& lights, const Vec3& z,
              const Vec3& n, std::size_t tri, double u0, double u1, double u2) {
  double E = 0;
  for (const auto& l : rc.points) {
    const Vec3 d = l.position - z;
    const double r2 = dot(d, d);
    const double c = dot(n, d) / std::sqrt(r2);
    if (c > 0 && rays.visible(l.position, z, tri)) E += l.power * c / (4 * M_PI * r2);
  }
  if (lights.has_area()) {
    LightSampler::AreaSample a = lights.sample_area(u0, u1, u2);
    if (a.tri != tri) {
      const Vec3 d = a.p - z;
      const double r2 = dot(d, d), r = std::sqrt(r2);
      const double cz = dot(n, d) / r, cl = -dot(a.n, d) / r;
      if (cz > 0 && cl > 0 && rays.visible(z, a.p, tri)) E += a.radiance * cz * cl / r2 * a.inv_pdf;
    }
  }
  return E;
}

}  // namespace

double path_traced_irradiance(const std::vector<Triangle>& tris, const fast::EmbreeScene& rays, const RenderCase& rc,
                              const LightSampler& lights, const SurfacePoint& s, LightMode mode, int samples,
                              std::uint64_t seed, std::uint64_t pixel) {
  if (!s.hit) return 0;
  double sum = 0;
  const double tnear = bounce_tnear(tris);
  for (int j = 0; j < samples; ++j) {
    auto u = [&](int d) { return fast::uniform01(seed ^ 0x7265666572656e63ull, pixel, std::uint64_t(j), std::uint64_t(d)); };
    double E = 0;
    if (mode != LightMode::Indirect) E += direct(rays, rc, lights, s.x, s.n, s.tri, u(0), u(1), u(2));
    if (mode != LightMode::Direct) {
      Vec3 z = s.x, n = s.n;
      std::size_t tri = s.tri;
      double w = 1;
      for (int k = 0; k < 256; ++k) {
        const int b = 8 + 8 * k;
        const Vec3 d = cosine_direction(n, u(b), u(b + 1));
        fast::EmbreeScene::Hit h = rays.intersect(z, d, tri, tnear);
        if (h.tri == fast::EmbreeScene::kNone) break;
        const double rho = rc.albedo[h.tri];
        w *= rho;
        if (!(w > 0)) break;
        z = settle_on(tris[h.tri], h.p, -1.0 * d);
        n = facing_normal(tris[h.tri], -1.0 * d);
        tri = h.tri;
        E += w * direct(rays, rc, lights, z, n, tri, u(b + 2), u(b + 3), u(b + 4));
        const double q = std::min(rho, 0.9);
        if (!(u(b + 5) < q)) break;
        w /= q;
      }
    }
    sum += E;
  }
  return sum / samples;
}

}  // namespace vkd::render
