// vkd check CASE.json RESULTS.json: a CI gate. Judges another renderer's factors (in the output
// schema of `vkd factor`) against the exact ones. Exit 0: all pass; 1: some fail; 2: bad input.
#include <chrono>
#include <iostream>
#include <memory>

#include "check/golden_reference.h"
#include "check/result_check.h"
#include "command.h"
#include "vkd/atomic_file.h"
#include "vkd/error.h"
#include "vkd/format.h"
#include "vkd/json_lines.h"
#include "vkd/exact_domains.h"

#include <tbb/parallel_for.h>

namespace vkd::cli {

namespace {

struct CheckCliOptions {
  std::string case_path, results_path, junit;
  int threads = 0;        // 0: TBB's default (all cores)
  std::string reference;  // golden file (vkd factor --method exact output); empty: recompute
  CheckOptions opt;
};

nlohmann::json load_json(const std::string& path, const std::string& what) {
  const std::string text = read_file_bytes(path, what);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // The line of the byte before the error, counting a final newline (a truncated results file
    // names the line after its last one), as this command always has.
    long line = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    std::string what = e.what();
    auto p = what.find("syntax error");
    throw input_error(path, line, "malformed JSON: " + (p == std::string::npos ? what : what.substr(p)));
  } catch (const nlohmann::json::exception& e) {  // e.g. number overflow (1e999): the token's line
    throw json_syntax_error(path, text, e);
  }
}

std::string fmt(double v) { return format_g(v, 17); }
std::string fmt6(double v) { return format_g(v, 6); }  // options and test statistics: short

int run_check(const CheckCliOptions& o) {
  if (!(o.opt.rtol >= 0)) throw InputError("--rtol must be >= 0");
  if (!(o.opt.alpha > 0 && o.opt.alpha < 1)) throw InputError("--alpha must be in (0, 1)");
  if (!(o.opt.max_rel_stderr > 0)) throw InputError("--max-rel-stderr must be > 0");
  const auto t0 = std::chrono::steady_clock::now();
  Case c = load_case(o.case_path);
  print_warnings(c);
  std::vector<ExpectedQuery> expected;
  if (!o.reference.empty()) expected = load_golden(load_json(o.reference, "golden reference"), o.reference, c);
  const nlohmann::json results = load_json(o.results_path, "results");
  if (!o.reference.empty()) {
    require_golden_covers(expected, c, results, o.reference);
  } else {
    // Queries are independent: computed in parallel (the values do not depend on the threads).
    ExactReference ref(c.scene);
    const auto threads = thread_cap(o.threads);
    expected.resize(c.queries.size());
    tbb::parallel_for(std::size_t(0), c.queries.size(), [&](std::size_t qi) {
      const Query& q = c.queries[qi];
      ExactQueryResult r = ref.query(c.kernel, q.x, c.observer, q.ancestors, {});
      ExpectedQuery& e = expected[qi];
      e.full = r.full.factor.to_double();
      if (r.observer) e.observer = r.observer->factor.to_double();
      for (const auto& d : r.ancestors) e.ancestors.push_back(d.factor.to_double());
    }, tbb::simple_partitioner());
  }
  const CheckReport rep = check_results(expected, results, o.results_path, o.opt);
  const CheckRun run{std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), !o.reference.empty(),
                     o.reference};
  for (const auto& e : rep.entries) {
    if (e.pass) continue;
    std::cout << "FAIL " << o.case_path << " query " << e.query << " " << e.factor << ": expected " << fmt(e.expected)
              << ", given " << (e.given ? fmt(*e.given) : std::string("null"));
    if (e.stderr_) std::cout << " (stderr " << fmt(*e.stderr_) << ", z = " << fmt6(e.z) << ")";
    std::cout << ": " << e.why << "\n";
  }
  std::cout << "vkd check: " << rep.entries.size() - rep.failures << " of " << rep.entries.size() << " entries pass ("
            << rep.stochastic << " z-tests at family-wise alpha " << fmt6(o.opt.alpha);
  if (rep.stochastic) std::cout << ", |z| <= " << fmt6(rep.z_crit);
  std::cout << "; rtol " << fmt6(o.opt.rtol) << ")\n";
  std::cout << "vkd check: exact reference " << (run.stored ? "stored in " + o.reference : std::string("recomputed"))
            << ", " << format_g(run.time_s, 3) << " s\n";
  if (!o.junit.empty()) write_file_atomic(o.junit, junit_xml(rep, o.case_path, run));
  return rep.failures == 0 ? 0 : 1;
}

}  // namespace

Command add_check(CLI::App& app) {
  auto o = std::make_shared<CheckCliOptions>();
  auto* sub = app.add_subcommand("check", "check another renderer's factors against the exact ones (exit 0 pass, 1 fail, 2 bad input)");
  sub->add_option("case", o->case_path, "case file (JSON)")->required();
  sub->add_option("results", o->results_path, "results in the output schema of vkd factor (JSON)")->required();
  sub->add_option("--rtol", o->opt.rtol, "relative tolerance of entries without stderr (default 1e-9)");
  sub->add_option("--alpha", o->opt.alpha, "family-wise level of the z-tests, Sidak-corrected (default 1e-3)");
  sub->add_option("--max-rel-stderr", o->opt.max_rel_stderr, "largest stderr accepted, relative to the factor (default 0.05)");
  sub->add_option("--reference", o->reference,
                  "golden file: the stored output of vkd factor CASE --method exact (its digest must match the "
                  "case); the exact factors are read from it, not recomputed");
  sub->add_option("--threads", o->threads, "worker threads of the recomputed reference (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--junit", o->junit, "also write a JUnit XML report to this file (atomically)");
  return {sub, [o] { return run_check(*o); }};
}

}  // namespace vkd::cli
