#include "render/renderer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>

#include "estimate/mc_normalizer.h"
#include "fast/embree_scene.h"
#include "render/camera.h"
#include "render/photon_tracer.h"
#include "render/stage_skips.h"
#include "render/surface_point.h"
#include "vkd/atomic_file.h"
#include "vkd/error.h"

namespace vkd::render {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <class F>
void for_pixels(long n, F f) {
  tbb::parallel_for(tbb::blocked_range<long>(0, n, 4), [&](const tbb::blocked_range<long>& r) {
    for (long i = r.begin(); i < r.end(); ++i) f(i);
  });
}

void box_of(const Vec3& x, const KernelBox& k, Vec3& lo, Vec3& hi) {
  for (int m = 0; m < 3; ++m) {
    lo[m] = std::nextafter(x[m] - k.h[m], -HUGE_VAL);
    hi[m] = std::nextafter(x[m] + k.h[m], HUGE_VAL);
  }
}

/// What every step of a render reads: the scene, its one Embree scene, the camera and its pixels'
/// first hits.
struct View {
  const std::vector<Triangle>& tris;
  const RenderCase& rc;
  const fast::EmbreeScene& rays;
  const Camera& cam;
  Vec3 y;     ///< the observer: the camera position
  long npix;  ///< width * height
  std::vector<SurfacePoint> sp;  ///< per pixel: the camera ray's first hit
};

/// The settings a render cannot run with, in the library's terms (InputError); the reference kind
/// with Auto resolved.
ReferenceKind checked_reference(const RenderCase& rc, const RenderSettings& s) {
  if (s.photons < 1) throw InputError("a render needs at least 1 photon path per pass (" + std::to_string(s.photons) + " asked)");
  if (s.iterations < 1) throw InputError("a render needs at least 1 pass (" + std::to_string(s.iterations) + " asked)");
  if (s.reference == ReferenceKind::Auto)
    return analytic_reference_applies(rc, s.light) ? ReferenceKind::Analytic : ReferenceKind::Path;
  if (s.reference == ReferenceKind::Analytic && !analytic_reference_applies(rc, s.light))
    throw InputError("the analytic reference needs point lights only and direct light only");
  return s.reference;
}

/// Primary hits: per pixel, x settled on the hit triangle and the normal facing the camera.
void primary_hits(View& v) {
  v.sp.assign(std::size_t(v.npix), SurfacePoint{});
  for_pixels(v.npix, [&](long i) {
    const Vec3 d = camera_direction(v.cam, int(i % v.cam.width), int(i / v.cam.width));
    fast::EmbreeScene::Hit h = v.rays.intersect(v.y, d);
    if (h.tri == fast::EmbreeScene::kNone) return;
    SurfacePoint& p = v.sp[std::size_t(i)];
    p.hit = true;
    p.tri = h.tri;
    p.x = settle_on(v.tris[h.tri], h.p, -1.0 * d);
    p.n = facing_normal(v.tris[h.tri], -1.0 * d);
  });
}

/// The hit pixels and the mask: the pixels whose box B(x) (the case's kernel) is near another surface.
void hits_and_mask(const View& v, const KernelBox& kernel, RenderResult& res) {
  res.hit.assign(std::size_t(v.npix), 0);
  res.mask.assign(std::size_t(v.npix), 0);
  for (long i = 0; i < v.npix; ++i) {
    const SurfacePoint& p = v.sp[std::size_t(i)];
    if (!p.hit) continue;
    res.hit[std::size_t(i)] = 1;
    ++res.hit_pixels;
    Vec3 lo, hi;
    box_of(p.x, kernel, lo, hi);
    if (near_other_surface(v.tris, p.tri, lo, hi)) res.mask[std::size_t(i)] = 1, ++res.mask_pixels;
  }
}

/// The reference image (irradiance times albedo / pi per hit pixel) and its time.
void reference_image(const View& v, const ExactReference& ref, const LightSampler& lights, const RenderSettings& s,
                     RenderResult& res) {
  res.reference = Image(v.cam.width, v.cam.height);
  auto t0 = Clock::now();
  if (res.reference_kind != ReferenceKind::None)
    for_pixels(v.npix, [&](long i) {
      const SurfacePoint& p = v.sp[std::size_t(i)];
      if (!p.hit) return;
      const double E = res.reference_kind == ReferenceKind::Analytic
                           ? analytic_direct_irradiance(ref, v.rc, p)
                           : path_traced_irradiance(v.tris, v.rays, v.rc, lights, p, s.light, s.reference_samples,
                                                    s.seed, std::uint64_t(i));
      res.reference.v[std::size_t(i)] = v.rc.albedo[p.tri] / M_PI * E;
    });
  res.reference_time_s = since(t0);
}

/// The photons of pass `it` (1-based) for the box scale of that pass; adds to the trace time.
TraceResult pass_photons(const View& v, const RenderSettings& s, int it, RenderResult& res) {
  TraceSettings ts;
  ts.paths = s.photons;
  ts.seed = s.seed;
  ts.iteration = std::uint64_t(it - 1);
  if (s.light == LightMode::Direct) ts.max_bounces = 0, ts.max_depth = 0;
  if (s.light == LightMode::Indirect) ts.min_depth = 1;
  auto tt = Clock::now();
  TraceResult tr = trace_photons(v.tris, v.rays, v.rc, ts);
  res.trace_time_s += since(tt);
  res.photons_stored += long(tr.photons.size());
  return tr;
}

/// The provable skips of a pass (stage_skips.h), per pixel: the box is empty; the view of B(x)
/// from y is free of occluders.
struct PassSkips {
  std::vector<char> empty, view_free;
};
PassSkips pass_skips(const View& v, const PhotonMap& map, const KernelBox& k) {
  PassSkips sk;
  sk.empty.assign(std::size_t(v.npix), 0);
  sk.view_free.assign(std::size_t(v.npix), 0);
  for_pixels(v.npix, [&](long i) {
    const SurfacePoint& p = v.sp[std::size_t(i)];
    if (!p.hit) return;
    Vec3 lo, hi;
    box_of(p.x, k, lo, hi);
    sk.empty[std::size_t(i)] = map.in_box(lo, hi).empty();
    Vec3 vlo = lo, vhi = hi;
    for (int m = 0; m < 3; ++m) {
      vlo[m] = std::nextafter(std::min(lo[m], v.y[m]), -HUGE_VAL);
      vhi[m] = std::nextafter(std::max(hi[m], v.y[m]), HUGE_VAL);
    }
    sk.view_free[std::size_t(i)] = only_coplanar_in(v.tris, p.tri, vlo, vhi, v.y, lo, hi);
  });
  return sk;
}

/// One stage over the pixels in one pass: adds the pass's share (1 / iterations) of the radiance,
/// the stage's time and its skip counts to si.
void stage_pass(const View& v, const RenderSettings& s, const DensityEstimator& est, const DensityEstimator& est_reuse,
                const ReuseNormalizer& reuse, const PassSkips& sk, StageImage& si) {
  const long reused0 = reuse.reused, total0 = reuse.total;
  std::atomic<long> sk_empty{0}, sk_view{0};
  auto ts0 = Clock::now();
  for_pixels(v.npix, [&](long i) {
    const SurfacePoint& p = v.sp[std::size_t(i)];
    if (!p.hit) return;
    double E = 0;
    if (s.auto_skip && sk.empty[std::size_t(i)]) {
      ++sk_empty;
    } else if (s.auto_skip && si.stage == Stage::VO && sk.view_free[std::size_t(i)]) {
      ++sk_view;
      E = est.estimate(p.x, p.tri, {Stage::None}).at(Stage::None).E;
    } else {
      const DensityEstimator& e = (s.auto_skip && si.stage == Stage::VONOVANA) ? est_reuse : est;
      E = e.estimate(p.x, p.tri, {si.stage}).at(si.stage).E;
    }
    si.image.v[std::size_t(i)] += v.rc.albedo[p.tri] / M_PI * E / s.iterations;
  });
  si.time_s += since(ts0);
  si.skipped_empty += sk_empty;
  si.skipped_view += sk_view;
  si.ancestors_reused += reuse.reused - reused0;
  si.ancestors_total += reuse.total - total0;
}

/// Metrics: each stage's RMSE and mean signed error against the reference, over the hit pixels and
/// over the mask.
void stage_errors(RenderResult& res) {
  if (res.reference_kind == ReferenceKind::None) return;
  for (StageImage& si : res.stages) {
    double se = 0, sb = 0, sem = 0, sbm = 0;
    for (std::size_t i = 0; i < si.image.v.size(); ++i) {
      if (!res.hit[i]) continue;
      const double d = si.image.v[i] - res.reference.v[i];
      se += d * d, sb += d;
      if (res.mask[i]) sem += d * d, sbm += d;
    }
    const double n = double(std::max<long>(res.hit_pixels, 1)), nm = double(std::max<long>(res.mask_pixels, 1));
    si.rmse = std::sqrt(se / n), si.bias = sb / n;
    si.rmse_mask = std::sqrt(sem / nm), si.bias_mask = sbm / nm;
  }
}

}  // namespace

const char* reference_kind_name(ReferenceKind k) {
  for (const auto& [name, v] : kReferenceKindNames)
    if (v == k) return name;
  return "?";
}

bool analytic_reference_applies(const RenderCase& rc, LightMode light) {
  return light == LightMode::Direct && rc.areas.empty();
}

RenderResult render(const Case& c, const RenderCase& rc, const RenderSettings& s,
                    const std::function<void(long, long)>& progress) {
  RenderResult res;
  res.reference_kind = checked_reference(rc, s);
  const auto& tris = c.scene.triangles;
  const fast::EmbreeScene rays(tris);  // the one Embree scene: camera rays, photons, reference, MC factors
  const ExactReference ref(c.scene);
  const std::unique_ptr<Normalizer> norm = make_normalizer(ref, s.normalize, s.mc_samples, s.seed, &rays, s.ancestor_samples);
  const ReuseNormalizer reuse(*norm, tris);
  View v{tris, rc, rays, rc.camera, rc.camera.position, long(rc.camera.width) * rc.camera.height, {}};
  // Progress: the hits and mask, the reference, then per pass its photons and each stage.
  const long steps = 2 + long(s.iterations) * long(1 + s.stages.size());
  long done = 0;
  auto step = [&] {
    if (progress) progress(++done, steps);
  };

  primary_hits(v);
  hits_and_mask(v, c.kernel, res);
  step();
  const LightSampler lights(tris, rc);
  reference_image(v, ref, lights, s, res);
  step();

  for (Stage st : s.stages) {
    StageImage si;
    si.stage = st;
    si.image = Image(v.cam.width, v.cam.height);
    res.stages.push_back(std::move(si));
  }
  res.emitted = lights.total_power();
  double h2 = 1;  // (h_i / h_1)^2
  for (int it = 1; it <= s.iterations; ++it) {
    if (it > 1) h2 *= (it - 1 + s.alpha) / double(it);
    const double hs = std::sqrt(h2);
    res.h_per_pass.push_back(hs);
    const KernelBox k{{hs * c.kernel.h[0], hs * c.kernel.h[1], hs * c.kernel.h[2]}};
    const PhotonMap map(pass_photons(v, s, it, res).photons);
    const DensityEstimator est(ref, *norm, k, v.y, map, s.coplanar);
    const DensityEstimator est_reuse(ref, reuse, k, v.y, map, s.coplanar);
    const PassSkips sk = s.auto_skip ? pass_skips(v, map, k) : PassSkips{};
    step();
    for (StageImage& si : res.stages) {
      stage_pass(v, s, est, est_reuse, reuse, sk, si);
      step();
    }
  }
  stage_errors(res);
  return res;
}

void write_render_outputs(const std::string& dir, const RenderResult& r) {
  std::filesystem::create_directories(dir);
  double mean = 0;
  for (std::size_t i = 0; i < r.reference.v.size(); ++i)
    if (r.hit[i]) mean += r.reference.v[i];
  mean /= double(std::max<long>(r.hit_pixels, 1));
  if (!(mean > 0)) {  // no reference: scale by the first stage
    for (std::size_t i = 0; !r.stages.empty() && i < r.stages[0].image.v.size(); ++i) mean += r.stages[0].image.v[i];
    mean /= double(std::max<long>(r.hit_pixels, 1));
  }
  // Exposure: the 95th percentile of the reference (else of the first stage) maps to white.
  std::vector<double> vals;
  const Image& base = r.reference_kind != ReferenceKind::None || r.stages.empty() ? r.reference : r.stages[0].image;
  for (std::size_t i = 0; i < base.v.size(); ++i)
    if (r.hit[i]) vals.push_back(base.v[i]);
  std::sort(vals.begin(), vals.end());
  const double p95 = vals.empty() ? 0 : vals[std::size_t(0.95 * double(vals.size() - 1))];
  const double exposure = p95 > 0 ? 1 / p95 : 1, scale = 0.5 * mean;
  if (r.reference_kind != ReferenceKind::None) {
    write_pfm(dir + "/reference.pfm", r.reference);
    write_png_tonemapped(dir + "/reference.png", r.reference, exposure);
  }
  std::ostringstream csv;
  csv.precision(9);
  csv << "stage,rmse,mean_signed_error,rmse_mask,mean_signed_error_mask,pixels,mask_pixels,time_s,time_rel_none,"
         "skipped_empty_box,skipped_vo_free_view,ancestor_factors_reused,ancestor_factors\n";
  double t_none = 0;
  for (const auto& s : r.stages)
    if (s.stage == Stage::None) t_none = s.time_s;
  for (const auto& s : r.stages) {
    const std::string name = kStageNames[std::size_t(s.stage)];
    write_pfm(dir + "/" + name + ".pfm", s.image);
    write_png_tonemapped(dir + "/" + name + ".png", s.image, exposure);
    if (r.reference_kind != ReferenceKind::None) write_png_difference(dir + "/" + name + "-diff.png", s.image, r.reference, scale);
    csv << name << ",";
    if (r.reference_kind != ReferenceKind::None)
      csv << s.rmse << "," << s.bias << "," << s.rmse_mask << "," << s.bias_mask;
    else
      csv << ",,,";
    csv << "," << r.hit_pixels << "," << r.mask_pixels << "," << s.time_s << ",";
    if (t_none > 0) csv << s.time_s / t_none;
    csv << "," << s.skipped_empty << "," << s.skipped_view << "," << s.ancestors_reused << "," << s.ancestors_total << "\n";
  }
  write_file_atomic(dir + "/stages.csv", csv.str());
}

}  // namespace vkd::render
