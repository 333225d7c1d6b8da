// vkd render CASE.json --out DIR: photon tracing, the paper's stages per pixel, progressive photon
// mapping and images against a reference (src/render/renderer.h).

#include <iostream>
#include <memory>

#include "choice.h"
#include "command.h"
#include "render/renderer.h"
#include "vkd/error.h"

namespace vkd::cli {

namespace {

struct RenderOptions {
  std::string case_path, out;
  std::string stages = "none,VO,VONO,VONOVA,VONOVANA";
  std::string normalize = "mc-cv", light = "all", reference = "auto", coplanar = "blind", ancestor_samples = "weighted";
  long photons = 20000;
  int iterations = 1, samples = 512, reference_samples = 256, threads = 0;
  std::uint64_t seed = 0;
  std::vector<int> resolution;
  bool keep_duplicates = false;
};

int run_render(const RenderOptions& o) {
  const auto threads = thread_cap(o.threads);
  Case c = load_case(o.case_path, /*need_queries=*/false);  // render uses the camera, not the queries
  print_warnings(c);
  render::RenderCase rc = render::load_render_case(c);
  if (!o.keep_duplicates)
    if (std::size_t n = render::drop_duplicated_triangles(c, rc))
      std::cerr << "vkd render: dropped " << n << " duplicated triangles (same vertex set as an earlier one; "
                << "--keep-duplicates keeps them)\n";
  if (!o.resolution.empty()) {
    if (o.resolution.size() != 2 || o.resolution[0] < 1 || o.resolution[1] < 1 || o.resolution[0] > 8192 || o.resolution[1] > 8192)
      throw InputError("--resolution needs W H in [1, 8192]");
    rc.camera.width = o.resolution[0], rc.camera.height = o.resolution[1];
  }
  render::RenderSettings s;
  if (o.stages == "auto") s.auto_skip = true;
  else s.stages = parse_stages(o.stages);
  s.normalize = parse_choice("--normalize", o.normalize, kNormalizationNames);
  s.mc_samples = o.samples;
  s.ancestor_samples = parse_choice("--ancestor-samples", o.ancestor_samples, kAncestorSamplesNames);
  s.photons = o.photons;
  s.iterations = o.iterations;
  s.seed = o.seed;
  s.reference = parse_choice("--reference", o.reference, render::kReferenceKindNames);
  s.reference_samples = o.reference_samples;
  s.coplanar = parse_choice("--coplanar-ancestors", o.coplanar, kCoplanarAncestorsNames);
  s.light = parse_choice("--light", o.light, render::kLightModeNames);
  if (s.photons < 1) throw InputError("--photons must be >= 1");
  if (s.iterations < 1) throw InputError("--iterations must be >= 1");
  if (s.normalize != Normalization::Exact && s.mc_samples < 1) throw InputError("--samples must be >= 1");
  if (s.reference == render::ReferenceKind::Analytic && !render::analytic_reference_applies(rc, s.light))
    throw InputError("--reference analytic needs point lights only and --light direct");
  render::RenderResult r = render::render(c, rc, s, progress_bar());
  render::write_render_outputs(o.out, r);
  std::cerr << "vkd render: " << r.photons_stored << " photons stored, reference (" << render::reference_kind_name(r.reference_kind) << ") "
            << r.reference_time_s << " s, tracing " << r.trace_time_s << " s; " << o.out << "/stages.csv\n";
  return 0;
}

}  // namespace

Command add_render(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  auto* sub = app.add_subcommand("render", "photon mapping with visible kernel domains, stage by stage, against a reference");
  sub->add_option("case", o->case_path, "case file (JSON) with optional lights, materials, camera")->required();
  sub->add_option("--out", o->out, "output folder (PFM, PNG, stages.csv)")->required();
  sub->add_option("--stages", o->stages, "comma-separated none,VO,VONO,VONOVA,VONOVANA, or auto (all, provable skips)");
  sub->add_option("--normalize", o->normalize, "exact | mc | mc-cv (default mc-cv)");
  sub->add_option("--samples", o->samples, "Monte Carlo samples per factor (mc, mc-cv; default 512)");
  sub->add_option("--ancestor-samples", o->ancestor_samples,
                  "weighted (default): mc-cv's VONOVANA factors get 128 samples each, then share 2N more where they "
                  "reduce the estimate's variance most, the observer's shadows as control | full: N samples and "
                  "its own shadows per ancestor");
  sub->add_option("--photons", o->photons, "light paths per pass (default 20000)");
  sub->add_option("--iterations", o->iterations, "progressive passes (default 1), alpha = 2/3");
  sub->add_option("--seed", o->seed, "seed (default 0)");
  sub->add_option("--light", o->light, "all | direct | indirect: which photons and which reference light (default all)");
  sub->add_option("--reference", o->reference, "auto | analytic | path | none (auto: analytic for point lights with --light direct)");
  sub->add_option("--reference-samples", o->reference_samples, "path tracer paths per pixel (default 256)");
  sub->add_option("--resolution", o->resolution, "W H: overrides the case camera's resolution")->expected(2);
  sub->add_option("--coplanar-ancestors", o->coplanar,
                  "blind (default): an ancestor in the plane of x's triangle does not see x (edge-on, no light "
                  "reaches x) | see: the point-to-point test alone, as vkd estimate's default");
  sub->add_flag("--keep-duplicates", o->keep_duplicates, "keep triangles that repeat an earlier one (they count twice in factors)");
  sub->add_option("--threads", o->threads, "worker threads (default: all cores); images do not depend on it");
  return {sub, [o] { return run_render(*o); }};
}

}  // namespace vkd::cli
