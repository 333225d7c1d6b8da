// vkd estimate CASE.json --photons FILE: the reference density estimate at each query, per stage.
#include <memory>

#include "choice.h"
#include "command.h"
#include "estimate/density_estimate.h"
#include "estimate/mc_normalizer.h"
#include "vkd/case_digest.h"
#include "vkd/error.h"
#include "vkd/shard.h"
#include "vkd/photon_io.h"

#include <tbb/parallel_for.h>

namespace vkd::cli {

namespace {

struct EstimateOptions {
  std::string case_path, photons_path;
  std::string stages = "none,VO,VONO,VONOVA,VONOVANA";
  std::string normalize = "exact";
  std::string coplanar = "see";
  std::string out;
  int samples = 512;
  std::uint64_t seed = 0;
  int threads = 0;  // 0: TBB's default (all cores)
  std::string shard;  // "I/N": only the queries k with k mod N == I (a part for vkd merge)
};

int run_estimate(const EstimateOptions& o) {
  const CoplanarAncestors coplanar = parse_choice("--coplanar-ancestors", o.coplanar, kCoplanarAncestorsNames);
  const Normalization normalize = parse_choice("--normalize", o.normalize, kNormalizationNames);
  if (normalize != Normalization::Exact && o.samples < 1) throw InputError("--samples must be >= 1");
  const Shard shard = shard_option(o.shard);
  Case c = load_case(o.case_path);
  print_warnings(c);
  std::vector<Stage> stages = parse_stages(o.stages);
  PhotonMap map(load_photons(o.photons_path, c.scene.triangles.size()));
  ExactReference ref(c.scene);
  std::unique_ptr<Normalizer> norm = make_normalizer(ref, normalize, o.samples, o.seed);
  DensityEstimator est(ref, *norm, c.kernel, c.observer, map, coplanar);
  ojson j;
  j["method"] = "estimate";
  j["normalize"] = norm->name();
  j["photons"] = map.photons().size();
  j["coplanar_ancestors"] = coplanar_ancestors_name(coplanar);
  j["queries"] = ojson::array();
  const auto threads = thread_cap(o.threads);
  // Queries in parallel (the estimator is const and its random streams depend on the query, not
  // on the thread); output, and the first error by query order, as a sequential run gives them.
  // The normalizer's random streams depend on the query's point, so a shard (the queries k with
  // k mod N == I) gives the same numbers as the whole run.
  const std::vector<std::size_t> mine = shard.select(c.queries.size());
  const std::size_t nq = mine.size();
  std::vector<PointEstimate> pes(nq);
  std::vector<std::string> errors(nq);
  tbb::parallel_for(std::size_t(0), nq, [&](std::size_t i) {
    try {
      pes[i] = est.estimate(c.queries[mine[i]].x, stages);
    } catch (const InputError& e) {
      errors[i] = e.what();
    }
  }, tbb::simple_partitioner());
  for (std::size_t i = 0; i < nq; ++i)
    if (!errors[i].empty()) throw InputError(c.path + ": queries[" + std::to_string(mine[i]) + "]: " + errors[i]);
  for (std::size_t i = 0; i < nq; ++i) {
    const PointEstimate& pe = pes[i];
    ojson jq;
    jq["triangle"] = pe.triangle;
    jq["F_t"] = number17(pe.F_t);
    if (pe.has(Stage::VONO) || pe.has(Stage::VONOVA) || pe.has(Stage::VONOVANA)) jq["F_observer"] = number17(pe.F_observer);
    ojson js = ojson::object();
    for (Stage s : stages) {
      const StageEstimate& st = pe.at(s);
      ojson e;
      e["E"] = number17(st.E);
      if (normalize != Normalization::Exact) e["E_stderr"] = number17(st.E_stderr);
      e["photons_used"] = st.photons_used;
      if (s == Stage::None || s == Stage::VO) e["F_t"] = number17(st.factor);
      if (s == Stage::VONO || s == Stage::VONOVA) e["F_observer"] = number17(st.factor);
      if (s == Stage::VONOVANA) e["distinct_ancestors"] = st.distinct_ancestors;
      js[kStageNames[std::size_t(s)]] = e;
    }
    jq["stages"] = js;
    jq["time_s"] = number17(pe.time_s);
    j["queries"].push_back(jq);
  }
  if (shard.sharded())
    mark_part(j, shard, c.queries.size(),
              run_digest(case_digest(c), "estimate",
                         {{"photons", sha256_digest(read_file_bytes(o.photons_path))}, {"stages", o.stages},
                          {"normalize", o.normalize}, {"coplanar-ancestors", o.coplanar},
                          {"samples", std::to_string(o.samples)}, {"seed", std::to_string(o.seed)}}),
              mine);
  emit_json(j, o.out);
  return 0;
}

}  // namespace

Command add_estimate(CLI::App& app) {
  auto o = std::make_shared<EstimateOptions>();
  auto* sub = app.add_subcommand("estimate", "reference density estimate of a photon map at the case's queries");
  sub->add_option("case", o->case_path, "case file (JSON); each query's x lies on a scene triangle")->required();
  sub->add_option("--photons", o->photons_path, "photons: CSV px,py,pz,ax,ay,az,power,tri or JSON")->required();
  sub->add_option("--stages", o->stages, "comma-separated: none,VO,VONO,VONOVA,VONOVANA (default all)");
  sub->add_option("--normalize", o->normalize, "exact (default) | mc | mc-cv (Monte Carlo factors, E_stderr)");
  sub->add_option("--samples", o->samples, "Monte Carlo samples per factor (mc, mc-cv; default 512)");
  sub->add_option("--seed", o->seed, "Monte Carlo seed (default 0)");
  sub->add_option("--coplanar-ancestors", o->coplanar,
                  "see (default): VA is the point-to-point contract alone | blind: an ancestor in the plane "
                  "of x's triangle does not see x (edge-on; unbiased VONOVANA at corners)");
  sub->add_option("--threads", o->threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--out", o->out, "write the JSON to this file (atomically) instead of stdout");
  sub->add_option("--shard", o->shard,
                  "I/N: only the queries k with k mod N == I, as a part for vkd merge (each query carries its index)");
  return {sub, [o] { return run_estimate(*o); }};
}

}  // namespace vkd::cli
