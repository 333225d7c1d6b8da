// factor_method.h: the methods that compute normalization factors, one table for every command
// (vkd factor --method, vkd stability --methods, vkd report).
#pragma once
#include <array>
#include <utility>

namespace vkd {

/// exact: the CGAL reference (reference/); closed-form: F of the full domain, no visibility;
/// float-split: visibility by polygon splitting in double; mc, mc-stratified, mc-cv: Monte Carlo
/// estimators (src/fast/), with a stderr.
enum class FactorMethod { Exact, ClosedForm, FloatSplit, Mc, McStratified, McCv };

/// The names, as the command line takes them and the outputs write them ("method").
constexpr std::array<std::pair<const char*, FactorMethod>, 6> kFactorMethodNames = {{
    {"exact", FactorMethod::Exact},
    {"closed-form", FactorMethod::ClosedForm},
    {"float-split", FactorMethod::FloatSplit},
    {"mc", FactorMethod::Mc},
    {"mc-stratified", FactorMethod::McStratified},
    {"mc-cv", FactorMethod::McCv},
}};

constexpr const char* factor_method_name(FactorMethod m) {
  for (const auto& [name, v] : kFactorMethodNames)
    if (v == m) return name;
  return "?";
}

/// True for the Monte Carlo estimators (a value with a stderr, from samples and a seed).
constexpr bool is_stochastic(FactorMethod m) {
  return m == FactorMethod::Mc || m == FactorMethod::McStratified || m == FactorMethod::McCv;
}

}  // namespace vkd
