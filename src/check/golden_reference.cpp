#include "check/golden_reference.h"

#include "vkd/case_digest.h"
#include "vkd/error.h"

namespace vkd {

using nlohmann::json;

std::vector<ExpectedQuery> load_golden(const json& g, const std::string& path, const Case& c) {
  auto bad = [&](const std::string& msg) { return input_error(path, 0, "golden reference: " + msg); };
  if (!g.is_object()) throw bad("expected the JSON object written by vkd factor --method exact");
  if (!g.contains("method") || g["method"] != "exact")
    throw bad("not made by vkd factor --method exact (method " + (g.contains("method") ? g["method"].dump() : "absent") + ")");
  if (!g.contains("digest") || !g["digest"].is_string())
    throw bad("has no \"digest\" (made by a vkd older than the golden-reference contract: make it again)");
  const std::string want = case_digest(c);
  if (g["digest"] != want)
    throw bad("digest " + g["digest"].get<std::string>() + " does not match the case " + c.path + " (" + want +
              "): another scene, kernel, observer or query set");
  if (!g.contains("queries") || !g["queries"].is_array()) throw bad("expected \"queries\": [...]");
  const json& jq = g["queries"];
  if (jq.size() != c.queries.size())
    throw bad("has " + std::to_string(jq.size()) + " queries, the case has " + std::to_string(c.queries.size()));
  std::vector<ExpectedQuery> out(jq.size());
  for (std::size_t q = 0; q < jq.size(); ++q) {
    const std::string w = "queries[" + std::to_string(q) + "]";
    const json& o = jq[q];
    auto number = [&](const json& v, const std::string& where) {
      if (!v.is_number()) throw bad(where + ": expected a number");
      return v.get<double>();
    };
    if (!o.is_object() || !o.contains("full")) throw bad(w + ": lacks the full factor");
    out[q].full = number(o["full"], w + ".full");
    if (c.observer) {
      if (!o.contains("observer")) throw bad(w + ": lacks the observer factor");
      out[q].observer = number(o["observer"], w + ".observer");
      if (o.contains("ancestors")) {
        const json& ja = o["ancestors"];
        const std::size_t n = c.queries[q].ancestors.size();
        if (!ja.is_array() || (ja.size() != n && !ja.empty()))
          throw bad(w + ".ancestors: expected " + std::to_string(n) + " factors (or none, --sides observer)");
        for (std::size_t a = 0; a < ja.size(); ++a)
          out[q].ancestors.push_back(number(ja[a], w + ".ancestors[" + std::to_string(a) + "]"));
      }
    } else if (o.contains("observer")) {
      throw bad(w + ": has an observer factor, the case has no observer");
    }
  }
  return out;
}

void require_golden_covers(const std::vector<ExpectedQuery>& golden, const Case& c, const json& results,
                           const std::string& path) {
  if (!results.is_object() || !results.contains("queries") || !results["queries"].is_array()) return;
  const json& jq = results["queries"];
  for (std::size_t q = 0; q < jq.size() && q < golden.size(); ++q) {
    const json& o = jq[q];
    if (!o.is_object()) continue;
    const std::string w = "queries[" + std::to_string(q) + "]";
    if (o.contains("ancestors") && o["ancestors"].is_array() && !o["ancestors"].empty() &&
        golden[q].ancestors.size() != c.queries[q].ancestors.size())
      throw input_error(path, 0, "golden reference: " + w +
                                     " lacks the ancestor factors that the results claim (made with --sides observer?)");
  }
}

}  // namespace vkd
