// renderer.h: `vkd render`, end to end. Per pixel the camera ray's first hit x (Embree) is the
// estimation point and the camera position the observer y; the radiance of stage s is
// albedo(x) / pi times the DensityEstimator's irradiance (the estimator of `vkd estimate`).
// Progressive photon mapping (Knaus and Zwicker 2011): K passes of N fresh photons each, the box
// half-widths of pass i+1 are those of pass i times sqrt((i + alpha) / (i + 1)) (i from 1), and the
// image is the mean of the passes. Each stage is computed in its own pass over the pixels, so its
// time is its own cost. One Embree scene serves the camera rays, the photons, the path-traced
// reference and the Monte Carlo factors.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "estimate/density_estimate.h"
#include "estimate/normalizer.h"
#include "render/image_io.h"
#include "render/reference_image.h"
#include "render/render_case.h"

namespace vkd::render {

/// The image the stages are compared with: Analytic (the closed form: point lights, direct light),
/// Path (the path tracer), None; Auto picks Analytic where it applies, else Path.
enum class ReferenceKind { Auto, Analytic, Path, None };
constexpr std::array<std::pair<const char*, ReferenceKind>, 4> kReferenceKindNames = {
    {{"auto", ReferenceKind::Auto}, {"analytic", ReferenceKind::Analytic}, {"path", ReferenceKind::Path},
     {"none", ReferenceKind::None}}};
const char* reference_kind_name(ReferenceKind k);
/// The analytic reference applies: point lights only and direct light only.
bool analytic_reference_applies(const RenderCase& rc, LightMode light);

struct RenderSettings {
  std::vector<Stage> stages{Stage::None, Stage::VO, Stage::VONO, Stage::VONOVA, Stage::VONOVANA};
  bool auto_skip = false;          ///< every stage with the provable skips of stage_skips.h
  Normalization normalize = Normalization::McCv;
  int mc_samples = 512;            ///< per factor (Mc, McCv); >= 1
  AncestorSamples ancestor_samples = AncestorSamples::Weighted;  ///< McCv's ancestor factors (mc_normalizer.h)
  long photons = 20000;            ///< light paths per pass; >= 1
  int iterations = 1;              ///< progressive passes; >= 1
  double alpha = 2.0 / 3.0;
  std::uint64_t seed = 0;
  LightMode light = LightMode::All;
  ReferenceKind reference = ReferenceKind::Auto;  ///< Analytic needs analytic_reference_applies
  int reference_samples = 256;
  /// Ancestors in the plane of x's triangle: blind (they send no light to x) by default here;
  /// `see` is the literal point-to-point contract (`vkd estimate`'s default), biased at corners.
  CoplanarAncestors coplanar = CoplanarAncestors::Blind;
};

struct StageImage {
  Stage stage;
  Image image;
  double time_s = 0;
  long skipped_empty = 0, skipped_view = 0, ancestors_reused = 0, ancestors_total = 0;
  double rmse = 0, bias = 0, rmse_mask = 0, bias_mask = 0;
};

struct RenderResult {
  Image reference;
  ReferenceKind reference_kind = ReferenceKind::None;  ///< Analytic, Path or None (never Auto)
  double reference_time_s = 0, trace_time_s = 0;
  std::vector<StageImage> stages;
  std::vector<char> hit, mask;  ///< per pixel: the ray hit a surface; B(x) is near another surface
  long hit_pixels = 0, mask_pixels = 0;
  long photons_stored = 0;
  double emitted = 0;
  std::vector<double> h_per_pass;  ///< box half-width scale per pass (h / h_1)
};

/// The steps: primary hits and the mask, the reference, then per pass its photons and each stage
/// over the pixels, then the errors against the reference. `progress(done, total)` (when set) after
/// each of those steps: 2 + iterations (1 + stages) of them. Throws InputError for settings out of
/// range (photons, iterations or samples below 1, an analytic reference where it does not apply).
RenderResult render(const Case& c, const RenderCase& rc, const RenderSettings& s,
                    const std::function<void(long, long)>& progress = {});

/// Writes reference.{pfm,png}, STAGE.{pfm,png}, STAGE-diff.png and stages.csv into `dir` (created),
/// every file atomically. Exposure: the reference's 95th percentile maps to white; difference scale: half the mean
/// reference radiance over hit pixels (the same for every stage).
void write_render_outputs(const std::string& dir, const RenderResult& r);

}  // namespace vkd::render
