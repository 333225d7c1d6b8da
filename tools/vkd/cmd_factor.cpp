// vkd factor CASE.json --method NAME: normalization factors of every query, as JSON on stdout.
#include <chrono>
#include <memory>

#include "choice.h"
#include "command.h"
#include "vkd/case_digest.h"
#include "vkd/closed_form.h"
#include "vkd/error.h"
#include "vkd/shard.h"
#include "vkd/exact_domains.h"
#include "fast/estimate_json.h"
#include "fast/estimator.h"
#include "fast/factor_method.h"
#include "fast/float_split.h"
#include "fast/triangle_bvh.h"

#include <tbb/parallel_for.h>

namespace vkd::cli {

namespace {

struct FactorOptions {
  std::string case_path;
  std::string method = "exact";
  int digits = 0;                   // 0: 17 significant digits (the correctly rounded double)
  std::string sides = "ancestors";  // observer | ancestors
  std::string out;                  // optional output file (written atomically); stdout otherwise
  int samples = 512;                // stochastic methods
  unsigned long long seed = 0;
  int threads = 0;                  // 0: TBB's default (all cores)
  bool timing = false;              // stochastic methods: add time_s (not reproducible)
  std::string shard;                // "I/N": only the queries k with k mod N == I (a part for vkd merge)
  bool stats = false;               // exact: add each query's ExactStats
};

ojson exact_query_json(const ExactQueryResult& r, bool photons, int digits, bool stats) {
  ojson jq;
  jq["full"] = exact_number(r.full.factor, digits);
  if (r.observer) {
    jq["observer"] = exact_number(r.observer->factor, digits);
    jq["ancestors"] = ojson::array();
    for (const auto& d : r.ancestors) jq["ancestors"].push_back(exact_number(d.factor, digits));
  }
  ojson a;
  a["full"] = exact_number(r.full.area, digits);
  if (r.observer) {
    a["observer"] = exact_number(r.observer->area, digits);
    a["ancestors"] = ojson::array();
    for (const auto& d : r.ancestors) a["ancestors"].push_back(exact_number(d.area, digits));
  }
  jq["area"] = a;
  if (photons) {
    jq["photons"] = ojson::array();
    for (const auto& p : r.photons)
      jq["photons"].push_back({{"observer_visible", p.observer_visible}, {"ancestor_visible", p.ancestor_visible}});
  }
  jq["skipped"] = r.skipped;
  if (stats) {
    const ExactStats& s = r.stats;
    jq["stats"] = {{"receivers", s.receivers}, {"passes", s.passes}, {"candidates", s.candidates},
                   {"shadows", s.shadows}, {"arrangements", s.arrangements}, {"curves", s.curves}, {"edges", s.edges}};
  }
  jq["time_s"] = number17(r.time_s);
  return jq;
}

int run_factor(const FactorOptions& o) {
  const FactorMethod method = parse_choice("--method", o.method, kFactorMethodNames);
  const Shard shard = shard_option(o.shard);
  Case c = load_case(o.case_path);
  print_warnings(c);
  // The queries this run computes, in case order (all of them unless sharded). Stochastic
  // methods draw each query's random stream from its index in the case, so a shard gives the
  // same numbers as the whole run.
  const std::vector<std::size_t> mine = shard.select(c.queries.size());
  ojson j;
  j["method"] = o.method;
  // What a golden file is checked against (vkd check --reference): the case's content.
  if (method == FactorMethod::Exact) j["digest"] = case_digest(c);
  j["queries"] = ojson::array();
  const auto threads = thread_cap(o.threads);
  if (method == FactorMethod::Exact) {
    ExactReference ref(c.scene);
    ExactOptions eo;
    eo.ancestors = o.sides == "ancestors";
    // Queries are independent: computed in parallel, written in case order (exact results do not
    // depend on the number of threads; only time_s does).
    std::vector<ojson> out(mine.size());
    tbb::parallel_for(std::size_t(0), mine.size(), [&](std::size_t i) {
      const auto& q = c.queries[mine[i]];
      ExactQueryResult r = ref.query(c.kernel, q.x, c.observer, q.ancestors, q.photons, eo);
      out[i] = exact_query_json(r, !q.photons.empty(), o.digits, o.stats);
    }, tbb::simple_partitioner());
    for (auto& jq : out) j["queries"].push_back(std::move(jq));
  } else if (method == FactorMethod::ClosedForm) {
    for (std::size_t qi : mine) {
      const auto& q = c.queries[qi];
      auto t0 = std::chrono::steady_clock::now();
      ClosedForm r = closed_form_full(c.scene.triangles, c.kernel, q.x);
      double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ojson jq;
      jq["full"] = number17(r.full);
      jq["area"] = {{"full", number17(r.area)}};
      jq["stderr"] = {{"full", number17(0)}};
      jq["time_s"] = number17(dt);
      j["queries"].push_back(jq);
    }
  }
  // --- further methods ------------------------------------------------------------------------
  else if (is_stochastic(method)) {
    auto est = fast::make_estimator(method);
    if (o.samples < 2) throw InputError("--samples must be at least 2 for method '" + o.method + "' (a stderr needs two)");
    fast::EmbreeScene rays(c.scene.triangles);
    const fast::FastScene fs{c.scene.triangles, rays};
    fast::EstimatorSettings set{o.samples, o.seed};
    j.erase("queries");  // keep the run's settings before the queries
    j["sampler"] = est->sampler();
    j["samples"] = o.samples;
    j["seed"] = o.seed;
    j["queries"] = ojson::array();
    for (std::size_t qi : mine) {
      const auto& q = c.queries[qi];
      j["queries"].push_back(fast::estimate_json(est->estimate(fs, c.kernel, q.x, c.observer, q.ancestors, qi, set), o.timing));
    }
  } else if (method == FactorMethod::FloatSplit) {
    fast::EmbreeScene rays(c.scene.triangles);
    const fast::TriangleBvh bvh(c.scene.triangles);
    const fast::FastScene fs{c.scene.triangles, rays, &bvh};
    // Queries in parallel, written in case order (deterministic: the values do not depend on the
    // number of threads).
    std::vector<fast::FloatSplitEstimate> rs(mine.size());
    tbb::parallel_for(std::size_t(0), mine.size(), [&](std::size_t i) {
      const auto& q = c.queries[mine[i]];
      rs[i] = fast::float_split(fs, c.kernel, q.x, c.observer, q.ancestors);
    }, tbb::simple_partitioner());
    std::size_t failed = 0;
    for (const fast::FloatSplitEstimate& r : rs) {
      ojson jq = fast::estimate_json(r.estimate, o.timing);
      jq.erase("samples");
      jq["pieces"] = r.pieces;
      jq["failures"] = r.failures;
      if (!r.failures.empty()) ++failed;
      j["queries"].push_back(jq);
    }
    j["failed_queries"] = failed;
  }
  if (shard.sharded())
    mark_part(j, shard, c.queries.size(),
              run_digest(case_digest(c), "factor",
                         {{"method", o.method}, {"digits", std::to_string(o.digits)}, {"sides", o.sides},
                          {"samples", std::to_string(o.samples)}, {"seed", std::to_string(o.seed)},
                          {"timing", o.timing ? "1" : "0"}, {"stats", o.stats ? "1" : "0"}}),
              mine);
  emit_json(j, o.out);
  return 0;
}

}  // namespace

Command add_factor(CLI::App& app) {
  auto o = std::make_shared<FactorOptions>();
  auto* sub = app.add_subcommand("factor", "normalization factors of a case's queries, as JSON");
  sub->add_option("case", o->case_path, "case file (JSON)")->required();
  sub->add_option("--method", o->method, choice_list(kFactorMethodNames) + " (default exact)");
  sub->add_option("--digits", o->digits, "significant digits of exact values (1..50; default 17)")
      ->check(CLI::Range(1, 50));
  sub->add_option("--sides", o->sides, "observer: D(y,x) only; ancestors: also V(y,x,a_j) (default)")
      ->check(CLI::IsMember({"observer", "ancestors"}));
  sub->add_option("--samples", o->samples, "samples per query for stochastic methods (default 512)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--seed", o->seed, "random seed (default 0)");
  sub->add_option("--threads", o->threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--stats", o->stats, "exact: add each query's engine work counts (receivers, shadows, arrangements, ...)");
  sub->add_flag("--timing", o->timing, "stochastic methods: add time_s per query (not reproducible)");
  sub->add_option("--out", o->out, "write the JSON to this file (atomically) instead of stdout");
  sub->add_option("--shard", o->shard,
                  "I/N: only the queries k with k mod N == I, as a part for vkd merge (each query carries its index)");
  return {sub, [o] { return run_factor(*o); }};
}

}  // namespace vkd::cli
