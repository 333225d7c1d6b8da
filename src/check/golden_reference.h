// golden_reference.h: exact factors stored once (a golden file) instead of recomputed (`vkd check
// --reference`).
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "check/result_check.h"
#include "vkd/case.h"

namespace vkd {

/// The exact factors of `c` read from a golden file: the parsed output of `vkd factor CASE
/// --method exact` (any --digits; 30 recommended), which carries the case's digest
/// (vkd/case_digest.h). One ExpectedQuery per query, in case order. A query's `ancestors` is
/// empty when the file was made with `--sides observer`.
/// Throws InputError naming `golden_path` when the file was not made by --method exact, has no
/// digest or one that differs from case_digest(c), or has not the case's queries and factors
/// (a query missing, a non-number, an ancestor list of another length).
/// \warning A value stored with D > 17 digits is read as the double nearest to that decimal: it
/// equals the correctly rounded exact value unless the exact value lies within 10^-D (relative) of
/// a midpoint between two doubles. With the default 17 digits it is the correctly rounded value.
std::vector<ExpectedQuery> load_golden(const nlohmann::json& golden, const std::string& golden_path, const Case& c);

/// Throws InputError naming `golden_path` when `results` (the schema of check_results) claims a
/// factor that the golden file lacks: ancestor factors of a query whose ancestors the golden file
/// does not hold (made with --sides observer; load_golden already requires the full and observer
/// factors). Results of the wrong
/// shape are left to check_results, which names the results file.
void require_golden_covers(const std::vector<ExpectedQuery>& golden, const Case& c, const nlohmann::json& results,
                           const std::string& golden_path);

}  // namespace vkd
