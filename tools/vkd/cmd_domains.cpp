// vkd domains CASE.json --out DIR [--query I]: every domain of the case's queries as VTK files for
// ParaView (DIR/query-I/*.vtp, DIR/query-I.vtm, DIR/scene.vtp). See README "Inspecting domains".
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "command.h"
#include "io/vtk_domains.h"
#include "vkd/error.h"
#include "vkd/shard.h"
#include "vkd/exact_cells.h"
#include "vkd/exact_domains.h"

#include <tbb/parallel_for.h>

namespace vkd::cli {

namespace {

struct DomainsOptions {
  std::string case_path;
  std::string out;
  long query = -1;  // -1: all queries
  int threads = 0;  // 0: TBB's default (all cores)
  std::string shard;  // "I/N": only the queries k with k mod N == I
};

std::vector<LabelledPoint> query_points(const Case& c, const Query& q) {
  std::vector<LabelledPoint> pts;
  pts.push_back({"x", 0, q.x});
  if (c.observer) pts.push_back({"observer", 1, *c.observer});
  for (std::size_t j = 0; j < q.ancestors.size(); ++j) pts.push_back({"ancestor-" + std::to_string(j), 2, q.ancestors[j]});
  for (std::size_t j = 0; j < q.photons.size(); ++j) {
    pts.push_back({"photon-" + std::to_string(j), 3, q.photons[j].p});
    pts.push_back({"photon-" + std::to_string(j) + "-ancestor", 4, q.photons[j].ancestor});
  }
  return pts;
}

int run_domains(const DomainsOptions& o) {
  namespace fs = std::filesystem;
  const Shard shard = shard_option(o.shard);
  if (shard.sharded() && o.query >= 0) throw InputError("--shard and --query: give one of them");
  Case c = load_case(o.case_path);
  print_warnings(c);
  if (c.queries.empty()) throw InputError(o.case_path + ": the case has no queries");
  if (o.query >= long(c.queries.size()))
    throw InputError("--query " + std::to_string(o.query) + ": the case has " + std::to_string(c.queries.size()) +
                     " queries (0.." + std::to_string(c.queries.size() - 1) + ")");
  // Every check on the input is above; the output folder is checked before anything is written.
  std::error_code ec;
  if (fs::exists(o.out, ec) && !fs::is_directory(o.out, ec))
    throw InputError(o.out + ": --out exists and is not a folder");
  fs::create_directories(o.out, ec);
  if (ec) throw InputError(o.out + ": cannot create the output folder (" + ec.message() + ")");
  if (access(o.out.c_str(), W_OK) != 0) throw InputError(o.out + ": the output folder is not writable");

  const fs::path dir(o.out);
  write_scene_vtp((dir / "scene.vtp").string(), c.scene);
  ExactReference ref(c.scene);
  ExactOptions eo;
  eo.keep_pieces = true;
  eo.hidden = true;
  // The queries written: one (--query), a shard's (--shard I/N: k mod N == I; the shards of one
  // run write disjoint query folders and the same scene.vtp, so together, into one folder, they
  // write what the unsharded run writes), or all.
  const std::vector<std::size_t> mine =
      o.query < 0 ? shard.select(c.queries.size()) : std::vector<std::size_t>{std::size_t(o.query)};
  const auto threads = thread_cap(o.threads);
  // Queries are computed in parallel, a batch at a time (their pieces are kept until written),
  // and written in order by this thread (the files do not depend on the number of threads).
  const std::size_t batch = 8;
  std::vector<ExactQueryResult> results;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const std::size_t qi = mine[i];
    const Query& q = c.queries[qi];
    if (i % batch == 0) {
      const std::size_t n = std::min(batch, mine.size() - i);
      results.assign(n, ExactQueryResult{});
      tbb::parallel_for(std::size_t(0), n, [&](std::size_t b) {
        const Query& qb = c.queries[mine[i + b]];
        results[b] = ref.query(c.kernel, qb.x, c.observer, qb.ancestors, qb.photons, eo);
      }, tbb::simple_partitioner());
    }
    ExactQueryResult& r = results[i % batch];
    const std::string name = "query-" + std::to_string(qi);
    fs::create_directories(dir / name);
    std::vector<std::pair<std::string, std::string>> blocks;
    auto domain = [&](const std::string& block, Domain& d) {
      split_cells(d, c.kernel, q.x);
      write_domain_vtp((dir / name / (block + ".vtp")).string(), d, c.kernel, q.x);
      blocks.push_back({block, name + "/" + block + ".vtp"});
    };
    write_box_vtp((dir / name / "box.vtp").string(), c.kernel, q.x);
    blocks.push_back({"box", name + "/box.vtp"});
    domain("clipped", r.full);
    if (r.observer) domain("observer", *r.observer);
    if (r.hidden) domain("hidden", *r.hidden);
    for (std::size_t j = 0; j < r.ancestors.size(); ++j) domain("ancestor-" + std::to_string(j), r.ancestors[j]);
    write_points_vtp((dir / name / "points.vtp").string(), query_points(c, q), c.kernel, q.x);
    blocks.push_back({"points", name + "/points.vtp"});
    blocks.push_back({"scene", "scene.vtp"});
    write_multiblock_vtm((dir / (name + ".vtm")).string(), blocks);
    std::cout << (dir / (name + ".vtm")).string() << "\n";
    r = ExactQueryResult{};  // its pieces are written: free them
  }
  return 0;
}

}  // namespace

Command add_domains(CLI::App& app) {
  auto o = std::make_shared<DomainsOptions>();
  auto* sub = app.add_subcommand("domains", "write every domain of the case's queries as VTK files for ParaView");
  sub->add_option("case", o->case_path, "case file (JSON)")->required();
  sub->add_option("--out", o->out, "output folder (created): query-I/*.vtp, query-I.vtm, scene.vtp")->required();
  sub->add_option("--query", o->query, "only query I (0-based; default: all)")->check(CLI::NonNegativeNumber);
  sub->add_option("--threads", o->threads, "worker threads (default: all cores); the files do not depend on it")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--shard", o->shard,
                  "I/N: only the queries k with k mod N == I (the shards' folders together are the unsharded one)");
  return {sub, [o] { return run_domains(*o); }};
}

}  // namespace vkd::cli
