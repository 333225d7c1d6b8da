// The writers of `vkd report` on a hand-made report with a failed float-split query (no repository
// case makes float-split fail): the failure is in report.csv (quoted) and report.json on every
// factor row of the query, report.md lists it and pools float-split over the other queries only.
#include "report/error_report.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace vkd;

namespace {

ReportRow row(const std::string& est, const std::string& kind, std::size_t q, double exact, double value, double t) {
  ReportRow r;
  r.case_name = "c.json";
  r.query = q;
  r.factor = "full";
  r.estimator = est;
  r.kind = kind;
  r.samples = kind == "stochastic" ? 16 : 0;
  r.seeds = kind == "stochastic" ? 2 : 0;
  r.exact = exact;
  r.mean = value;
  r.mean_signed_error = value - exact;
  r.rmse = std::fabs(value - exact);
  r.rel_rmse = std::isfinite(value) ? r.rmse / exact : NAN;
  r.mean_stderr = kind == "stochastic" ? 0.01 : 0;
  r.empirical_sd = NAN;
  r.time_s = t;
  r.exact_time_s = 1;
  return r;
}

}  // namespace

TEST_CASE("report writers: a failed float-split query is said, and left out of the pooled error") {
  ReportSettings s;
  s.samples = {16};
  s.seeds = 2;
  s.estimators = {"mc"};
  Report rep;
  rep.rows.push_back(row("mc", "stochastic", 0, 1, 1.1, 1e-5));
  rep.rows.push_back(row("mc", "stochastic", 1, 2, 2.2, 1e-5));
  rep.rows.push_back(row("float-split", "deterministic", 0, 1, 1 + 1e-15, 2e-5));
  ReportRow bad = row("float-split", "deterministic", 1, 2, NAN, 4e-5);
  bad.failures = {"exception: split, failed", "nan"};
  rep.rows.push_back(bad);
  rep.rows.push_back(row("exact", "deterministic", 0, 1, 1, 1));
  rep.rows.push_back(row("exact", "deterministic", 1, 2, 2, 1));
  rep.exact_time_s = {{"c.json", 1.0}};

  const std::string csv = report_csv(rep);
  CHECK(csv.find(",exact_time_per_query_s,kind,failures\n") != std::string::npos);
  CHECK(csv.find(",stochastic,\n") != std::string::npos);
  CHECK(csv.find(",deterministic,\"exception: split, failed; nan\"\n") != std::string::npos);

  const ojson j = report_json(rep, s);
  CHECK(j["deterministic"] == ojson({"float-split", "exact"}));
  CHECK(j["rows"][3]["failures"] == ojson({"exception: split, failed", "nan"}));
  CHECK(j["rows"][3]["rel_rmse"].is_null());
  CHECK(j["rows"][0]["kind"] == "stochastic");

  const std::string md = report_md(rep, s);
  // pooled over query 0 only (1e-15, up to the rounding of 1 + 1e-15); time: mean over both queries
  CHECK(md.find("| float-split | - | 1.11e-15 (1 of 2 queries failed) | (deterministic) | 3e-05 |") != std::string::npos);
  CHECK(md.find("| exact | - | 0 (reference) | (deterministic) | 1 |") != std::string::npos);
  CHECK(md.find("- float-split, query 1: exception: split, failed; nan\n") != std::string::npos);
}
