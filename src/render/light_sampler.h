// light_sampler.h: the case's lights as a distribution: emission samples for the photon tracer
// and next-event samples (direct irradiance) for the reference path tracer.
#pragma once
#include <cstddef>
#include <vector>

#include "render/render_case.h"

namespace vkd::render {

class LightSampler {
 public:
  LightSampler(const std::vector<Triangle>& tris, const RenderCase& rc);
  double total_power() const { return total_; }
  double area_power() const { return area_total_; }

  /// An emission sample from 4 uniforms: origin, unit direction, the light triangle (kNone for a
  /// point light).
  struct Emission {
    Vec3 origin, dir;
    std::size_t tri;
  };
  Emission emit(double u0, double u1, double u2, double u3, double u4) const;

  /// A point on the area lights chosen with probability proportional to power, from 3 uniforms:
  /// the point, its light's unit emitting normal, its radiance and 1 / pdf (area measure).
  struct AreaSample {
    Vec3 p, n;
    std::size_t tri;
    double radiance, inv_pdf;
  };
  bool has_area() const { return area_total_ > 0; }
  AreaSample sample_area(double u0, double u1, double u2) const;

 private:
  const std::vector<Triangle>& tris_;
  const RenderCase& rc_;
  std::vector<double> cdf_;       // over points then areas, by power
  std::vector<double> area_cdf_;  // over area triangles, by power
  std::vector<double> area_;      // area of each area-light triangle
  double total_ = 0, area_total_ = 0;
};

/// Uniform point on a triangle from two uniforms.
Vec3 triangle_point(const Triangle& T, double u1, double u2);
/// A cosine-weighted unit direction around the unit normal n.
Vec3 cosine_direction(const Vec3& n, double u1, double u2);

}  // namespace vkd::render
