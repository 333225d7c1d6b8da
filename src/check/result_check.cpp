#include "check/result_check.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "vkd/error.h"
#include "vkd/format.h"

namespace vkd {

namespace {

using nlohmann::json;

std::string fmt(double v) { return format_g(v, 17); }
std::string fmt6(double v) { return format_g(v, 6); }  // options and test statistics: short

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  return o;
}

// JUnit's time: decimal seconds (no exponent), to the microsecond.
std::string seconds(double t) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6f", t);
  return b;
}

}  // namespace

double normal_two_sided_critical(double p) {
  // P(|Z| > c) = erfc(c / sqrt 2), decreasing in c: bisection to full double precision.
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (std::erfc(mid / std::sqrt(2.0)) > p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

CheckReport check_results(const std::vector<ExpectedQuery>& expected, const json& results,
                          const std::string& path, const CheckOptions& opt) {
  auto bad = [&](const std::string& where, const std::string& msg) { return input_error(path, 0, where + ": " + msg); };
  if (!results.is_object() || !results.contains("queries") || !results["queries"].is_array())
    throw bad("results", "expected an object with \"queries\": [...]");
  const json& jq = results["queries"];
  if (jq.size() != expected.size())
    throw bad("queries", "has " + std::to_string(jq.size()) + " queries, the case has " + std::to_string(expected.size()));
  // value: a number, or null (the writer's NaN/infinity): absent.
  auto number = [&](const json& v, const std::string& where) -> std::optional<double> {
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) throw bad(where, "expected a number");
    return v.get<double>();
  };
  CheckReport rep;
  for (std::size_t q = 0; q < jq.size(); ++q) {
    const std::string w = "queries[" + std::to_string(q) + "]";
    const json& o = jq[q];
    if (!o.is_object()) throw bad(w, "expected an object");
    const json* se = nullptr;
    if (o.contains("stderr") && !o["stderr"].is_null()) {
      if (!o["stderr"].is_object()) throw bad(w + ".stderr", "expected an object of the factors' shape");
      se = &o["stderr"];
    }
    auto add = [&](const std::string& name, const json& v, const json* s, double exp, const std::string& where) {
      CheckEntry e;
      e.query = q;
      e.factor = name;
      e.expected = exp;
      e.given = number(v, where);
      if (s && !s->is_null()) {
        auto sv = number(*s, w + ".stderr." + name);
        if (!sv) {
          e.pass = false;
          e.why = "stderr is not finite";
        } else if (*sv < 0) {
          throw bad(w + ".stderr." + name, "negative stderr");
        } else if (*sv > 0) {
          e.stderr_ = sv;
          e.stochastic = true;
        }
      }
      rep.entries.push_back(e);
    };
    if (o.contains("full")) add("full", o["full"], se && se->contains("full") ? &(*se)["full"] : nullptr, expected[q].full, w + ".full");
    if (o.contains("observer")) {
      if (!expected[q].observer) throw bad(w + ".observer", "the case has no observer");
      add("observer", o["observer"], se && se->contains("observer") ? &(*se)["observer"] : nullptr, *expected[q].observer,
          w + ".observer");
    }
    if (o.contains("ancestors")) {
      const json& ja = o["ancestors"];
      if (!ja.is_array()) throw bad(w + ".ancestors", "expected an array");
      if (ja.size() != expected[q].ancestors.size())
        throw bad(w + ".ancestors", "has " + std::to_string(ja.size()) + " factors, the query has " +
                                        std::to_string(expected[q].ancestors.size()) + " ancestors");
      const json* sa = se && se->contains("ancestors") ? &(*se)["ancestors"] : nullptr;
      if (sa && !sa->is_null() && (!sa->is_array() || sa->size() != ja.size()))
        throw bad(w + ".stderr.ancestors", "expected an array of the ancestors' length");
      for (std::size_t a = 0; a < ja.size(); ++a) {
        const std::string n = "ancestors[" + std::to_string(a) + "]";
        add(n, ja[a], sa && !sa->is_null() ? &(*sa)[a] : nullptr, expected[q].ancestors[a], w + "." + n);
      }
    }
  }
  for (const auto& e : rep.entries) rep.stochastic += e.stochastic;
  if (rep.stochastic > 0) {
    // Sidak: per-test level 1 - (1 - alpha)^(1/m), computed without cancellation.
    const double per_test = -std::expm1(std::log1p(-opt.alpha) / double(rep.stochastic));
    rep.z_crit = normal_two_sided_critical(per_test);
  }
  for (auto& e : rep.entries) {
    if (!e.pass) continue;
    if (!e.given) {
      e.pass = false;
      e.why = "value is not finite";
    } else if (!e.stochastic) {
      const double tol = opt.rtol * std::fabs(e.expected);
      if (!(std::fabs(*e.given - e.expected) <= tol)) {
        e.pass = false;
        e.why = "relative error " + fmt(std::fabs(*e.given - e.expected) / std::fabs(e.expected)) + " > rtol " + fmt6(opt.rtol);
      }
    } else {
      e.z = (*e.given - e.expected) / *e.stderr_;
      if (*e.stderr_ > opt.max_rel_stderr * std::fabs(e.expected)) {
        e.pass = false;
        e.why = "stderr " + fmt(*e.stderr_) + " > max-rel-stderr " + fmt6(opt.max_rel_stderr) + " of the factor";
      } else if (!(std::fabs(e.z) <= rep.z_crit)) {
        e.pass = false;
        e.why = "|z| = " + fmt6(std::fabs(e.z)) + " > " + fmt6(rep.z_crit) + " (Sidak-corrected, " +
                std::to_string(rep.stochastic) + " z-tests)";
      }
    }
  }
  for (const auto& e : rep.entries) rep.failures += !e.pass;
  return rep;
}

std::string junit_xml(const CheckReport& r, const std::string& case_name, const CheckRun& run) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"vkd check\" tests=\"" << r.entries.size() << "\" failures=\"" << r.failures << "\">\n";
  x << "  <testsuite name=\"" << xml_escape(case_name) << "\" tests=\"" << r.entries.size() << "\" failures=\""
    << r.failures << "\" errors=\"0\" time=\"" << seconds(run.time_s) << "\">\n";
  x << "    <properties>\n      <property name=\"reference\" value=\"" << (run.stored ? "stored" : "recomputed") << "\"/>\n";
  if (run.stored) x << "      <property name=\"reference_file\" value=\"" << xml_escape(run.reference_file) << "\"/>\n";
  x << "    </properties>\n";
  for (const auto& e : r.entries) {
    x << "    <testcase classname=\"" << xml_escape(case_name) << "\" name=\"query " << e.query << " " << xml_escape(e.factor)
      << "\"";
    if (e.pass) {
      x << "/>\n";
      continue;
    }
    std::string msg = "expected " + fmt(e.expected) + ", given " + (e.given ? fmt(*e.given) : std::string("null")) +
                      (e.stderr_ ? " (stderr " + fmt(*e.stderr_) + ")" : "") + ": " + e.why;
    x << ">\n      <failure message=\"" << xml_escape(msg) << "\" type=\"" << (e.stochastic ? "z-test" : "rtol") << "\"/>\n"
      << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace vkd
