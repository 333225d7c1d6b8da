// stability.h: the stability report of `vkd stability` (issue 6). For every case, query, factor
// and non-exact method: the relative error against the exact factor, the failures by kind, and
// stiffness indicators of the query. Methods come from a table (stability_methods()): adding one
// (e.g. float-split) is one entry.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkd/case.h"

namespace vkd {

/// What a method returns for one query: the factors in case order, with the stochastic methods'
/// stderr (0 for deterministic ones) and, where the method builds pieces, their count for `full`.
struct MethodFactors {
  double full = 0;
  std::optional<double> observer;
  std::vector<double> ancestors;
  double stderr_full = 0;
  std::optional<double> stderr_observer;
  std::vector<double> stderr_ancestors;
  std::optional<long> full_pieces;  ///< non-empty clipped pieces of the full domain
};

/// Per-case state a method may build once (an Embree BVH, ...): created by `prepare`.
struct MethodState {
  virtual ~MethodState() = default;
};

struct StabilitySettings {
  int samples = 512;          ///< the fixed budget of stochastic methods
  unsigned long long seed = 0;
  double tolerance = 1e-12;   ///< deterministic methods: relative error above it is a failure
  double z_limit = 5;         ///< stochastic methods: |error| > z_limit stderr is a failure
};

struct StabilityMethod {
  std::string name;
  bool stochastic = false;
  std::function<std::unique_ptr<MethodState>(const Case&)> prepare;  ///< may be empty
  std::function<MethodFactors(const Case&, MethodState*, std::size_t query, const StabilitySettings&)> run;
};

/// The non-exact methods the report knows, in report order ("closed-form", "mc", ...).
std::vector<StabilityMethod> stability_methods();

/// One row of stability.csv: one case, query, factor and method.
struct StabilityRow {
  std::string case_name, note, method, factor;
  std::size_t query = 0;
  double exact = 0, value = 0, stderr_ = 0;
  double rel_error = 0;            ///< |value - exact| / exact; for exact == 0: |value| / (3/4 max h_i h_j)
  std::vector<std::string> failures;  ///< kinds: nan_inf, negative, observer_gt_full, exception, piece_count,
                                      ///< over_tolerance (deterministic), beyond_z (stochastic)
  std::string message;             ///< the exception's message, when one was thrown
  double dist_over_h = 0;          ///< |x|_inf / min h
  double axis_ratio = 1;           ///< max h / min h
  double min_angle_deg = 180;      ///< smallest angle of the non-degenerate triangles meeting B(x)
  long exact_pieces = 0, method_pieces = -1;
};

struct StabilityReport {
  std::vector<StabilityRow> rows;
  std::vector<std::string> methods;
  std::vector<std::string> cases;
};

/// Runs the exact reference and every method in `methods` (names from stability_methods()) on
/// every query of the already loaded cases. `progress(done, total)` after each query.
StabilityReport build_stability(const std::vector<Case>& cases, const std::vector<std::string>& methods,
                                const StabilitySettings& s, const std::function<void(long, long)>& progress);

std::string stability_csv(const StabilityReport& r);
/// Failure counts by method and kind, the worst relative error per method, and a table per case.
std::string stability_md(const StabilityReport& r, const StabilitySettings& s);

}  // namespace vkd
