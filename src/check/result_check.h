// result_check.h: judging someone else's factors against vkd's exact ones (`vkd check`).
#pragma once
#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace vkd {

/// The exact factors of one query, rounded to double (area units).
struct ExpectedQuery {
  double full = 0;
  std::optional<double> observer;  ///< when the case has an observer
  std::vector<double> ancestors;   ///< one per ancestor, in case order
};

struct CheckOptions {
  double rtol = 1e-9;            ///< entries without stderr: |given - exact| <= rtol |exact|
  double alpha = 1e-3;           ///< family-wise level of the z-tests (Sidak-corrected)
  double max_rel_stderr = 0.05;  ///< a claimed stderr above this fraction of |exact| fails
};

/// One claimed factor and its verdict.
struct CheckEntry {
  std::size_t query = 0;
  std::string factor;             ///< "full", "observer", "ancestors[j]"
  double expected = 0;
  std::optional<double> given;    ///< absent when the file has null (a NaN or infinity)
  std::optional<double> stderr_;  ///< present and > 0: a stochastic entry
  bool stochastic = false;
  double z = 0;                   ///< (given - expected) / stderr for stochastic entries
  bool pass = true;
  std::string why;                ///< for failures
};

struct CheckReport {
  std::vector<CheckEntry> entries;
  std::size_t stochastic = 0;  ///< number m of z-tests
  double z_crit = 0;           ///< two-sided critical |z| at per-test level 1 - (1 - alpha)^(1/m)
  std::size_t failures = 0;
};

/// Checks RESULTS (parsed JSON in the output schema of `vkd factor`: {"queries": [{"full",
/// "observer", "ancestors", "stderr": {same shape}}]}, any subset of the factors) against the
/// exact factors. A stderr of 0 or absent claims an exact value (rtol test); a positive stderr
/// makes a z-test. Throws InputError naming `results_path` when the file does not fit the case
/// (wrong number of queries or ancestors, an observer factor without observer, non-numbers,
/// negative stderr).
CheckReport check_results(const std::vector<ExpectedQuery>& expected, const nlohmann::json& results,
                          const std::string& results_path, const CheckOptions& opt);

/// The two-sided standard normal critical value c with P(|Z| > c) = p (0 < p < 1).
double normal_two_sided_critical(double p);

/// How a check ran: its wall-clock time and where the exact reference came from.
struct CheckRun {
  double time_s = 0;               ///< the whole check, case load included
  bool stored = false;             ///< true: read from a golden file; false: recomputed
  std::string reference_file;      ///< the golden file (when stored)
};

/// A JUnit XML report: one testsuite named after the case (with the run's time and, as
/// properties, "reference" = "stored" | "recomputed" and "reference_file"), one testcase per entry.
std::string junit_xml(const CheckReport& r, const std::string& case_name, const CheckRun& run);

}  // namespace vkd
