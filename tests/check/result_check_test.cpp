// Tests of the `vkd check` verdicts on hand-made result files (the CLI is tested by cli_test.sh).
#include <catch2/catch.hpp>

#include "check/result_check.h"
#include "vkd/error.h"

using namespace vkd;
using nlohmann::json;

namespace {
std::vector<ExpectedQuery> expected() {
  ExpectedQuery q;
  q.full = 0.1875;
  q.observer = 0.098876953125;
  q.ancestors = {0.098876953125, 0.05};
  return {q};
}
}  // namespace

TEST_CASE("normal critical values", "[check]") {
  CHECK(normal_two_sided_critical(0.05) == Approx(1.959963984540054).epsilon(1e-12));
  CHECK(normal_two_sided_critical(1e-3) == Approx(3.290526731491926).epsilon(1e-12));
}

TEST_CASE("check: exact values pass, a 1e-6 relative perturbation fails", "[check]") {
  json r = {{"queries", {{{"full", 0.1875}, {"observer", 0.098876953125}, {"ancestors", {0.098876953125, 0.05}}}}}};
  CheckReport ok = check_results(expected(), r, "r.json", {});
  CHECK(ok.failures == 0);
  CHECK(ok.entries.size() == 4);
  r["queries"][0]["ancestors"][1] = 0.05 * (1 + 1e-6);
  CheckReport bad = check_results(expected(), r, "r.json", {});
  REQUIRE(bad.failures == 1);
  CHECK(bad.entries[3].factor == "ancestors[1]");
  CHECK(!bad.entries[3].pass);
}

TEST_CASE("check: z-tests are Sidak-corrected and catch bias and oversized stderr", "[check]") {
  // Only the factors claimed are checked: observer alone, with a stderr.
  json r = {{"queries", {{{"observer", 0.098876953125 + 3.0 * 1e-3}, {"stderr", {{"observer", 1e-3}}}}}}};
  CheckReport one = check_results(expected(), r, "r.json", {});
  CHECK(one.stochastic == 1);
  CHECK(one.z_crit == Approx(3.290526731491926).epsilon(1e-9));
  CHECK(one.failures == 0);  // z = 3 < 3.29
  r["queries"][0]["observer"] = 0.098876953125 + 3.5 * 1e-3;
  CHECK(check_results(expected(), r, "r.json", {}).failures == 1);  // biased: z = 3.5
  r["queries"][0]["observer"] = 0.098876953125;
  r["queries"][0]["stderr"]["observer"] = 0.01;  // > 5% of the factor
  CHECK(check_results(expected(), r, "r.json", {}).failures == 1);
  // Four z-tests: the per-test level shrinks, so z = 3.5 passes.
  json r4 = {{"queries",
              {{{"full", 0.1875 + 3.5e-4},
                {"observer", 0.098876953125},
                {"ancestors", {0.098876953125, 0.05}},
                {"stderr", {{"full", 1e-4}, {"observer", 1e-4}, {"ancestors", {1e-4, 1e-4}}}}}}}};
  CheckReport four = check_results(expected(), r4, "r.json", {});
  CHECK(four.stochastic == 4);
  CHECK(four.z_crit > 3.6);
  CHECK(four.failures == 0);
}

TEST_CASE("check: results that do not fit the case are bad input", "[check]") {
  CHECK_THROWS_AS(check_results(expected(), json{{"queries", json::array()}}, "r.json", {}), InputError);
  CHECK_THROWS_AS(check_results(expected(), json{{"queries", {{{"ancestors", {0.1}}}}}}, "r.json", {}), InputError);
  CHECK_THROWS_AS(check_results(expected(), json{{"queries", {{{"full", "x"}}}}}, "r.json", {}), InputError);
  CHECK_THROWS_AS(check_results(expected(), json{{"queries", {{{"full", 0.1875}, {"stderr", {{"full", -1}}}}}}}, "r.json", {}),
                  InputError);
  // null (a NaN written by the renderer) is a failing entry, not bad input
  CHECK(check_results(expected(), json{{"queries", {{{"full", nullptr}}}}}, "r.json", {}).failures == 1);
}
