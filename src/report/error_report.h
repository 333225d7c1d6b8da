// error_report.h: error against run time of the fast estimators, judged by the exact factors
// (`vkd report`). For every case, query, factor, estimator and sample count: relative RMSE and
// mean signed error over R seeds, the mean claimed stderr, and the time per query. After them, the
// deterministic methods `float-split` and `exact` (the reference itself: error 0 by definition),
// one run per query each: one point on the same error-against-time plot.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "vkd/json_out.h"

namespace vkd {

struct ReportSettings {
  std::vector<int> samples = {16, 64, 256, 1024, 4096, 16384};  ///< powers of 4
  int seeds = 32;                                               ///< R seeds per point
  std::vector<std::string> estimators = {"mc", "mc-stratified", "mc-cv"};
};

/// The deterministic methods of the report, in the order of their rows.
inline const std::vector<std::string>& report_deterministic_methods() {
  static const std::vector<std::string> v = {"float-split", "exact"};
  return v;
}

/// One row of report.csv. Errors are in area units; relative ones divide by |exact| (empty
/// when exact is 0). time_s: mean wall-clock seconds per estimator call (one query).
/// Deterministic rows (kind "deterministic", after all stochastic rows): samples and seeds 0,
/// mean = the method's value, rmse = |value - exact|, rel_rmse = rmse / |exact|, claimed stderr 0,
/// empirical_sd NaN (one run); time_s = float-split: median of 3 timed runs; exact: the one
/// exact computation of the query, rounding to double included (= exact_time_s). `failures`:
/// float-split's failures of the query (every factor row of a failed query carries them).
struct ReportRow {
  std::string case_name, factor, estimator;
  std::size_t query = 0;
  int samples = 0, seeds = 0;
  double exact = 0, mean = 0, mean_signed_error = 0, rmse = 0, rel_rmse = 0, mean_stderr = 0, empirical_sd = 0;
  double time_s = 0, exact_time_s = 0;
  std::string kind = "stochastic";  ///< "stochastic" or "deterministic"
  std::vector<std::string> failures;
};

struct Report {
  std::vector<ReportRow> rows;
  std::vector<std::pair<std::string, double>> exact_time_s;  ///< per case: mean exact seconds per query
};

/// Runs every estimator on every query of every case (files), with the exact factors computed
/// once per query. `progress(done, total)` is called after each estimator run.
Report build_report(const std::vector<std::string>& case_paths, const ReportSettings& s,
                    const std::function<void(long, long)>& progress);

std::string report_csv(const Report& r);
ojson report_json(const Report& r, const ReportSettings& s);
/// A short Markdown table per case: relative RMSE (pooled over the case's queries and non-zero
/// factors) and time per query, per estimator and sample count, then one row per deterministic
/// method (float-split pooled over the queries without failures; failed queries listed).
std::string report_md(const Report& r, const ReportSettings& s);

}  // namespace vkd
