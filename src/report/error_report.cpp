#include "report/error_report.h"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "fast/estimator.h"
#include "fast/float_split.h"
#include "fast/triangle_bvh.h"
#include "vkd/case.h"
#include "vkd/exact_domains.h"
#include "vkd/format.h"

namespace vkd {

namespace {

std::string g17(double v) { return std::isfinite(v) ? format_g(v, 17) : ""; }
std::string g4(double v) { return format_g(v, 3); }
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string r = "\"";
  for (char ch : s) r += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return r + "\"";
}
std::string joined(const std::vector<std::string>& v) {
  std::string r;
  for (const auto& x : v) r += (r.empty() ? "" : "; ") + x;
  return r;
}

std::vector<double> flat(const fast::QueryEstimate& e, std::vector<double>* se) {
  se->assign(1, e.full.stderr_);
  if (e.observer) {
    se->push_back(e.observer->stderr_);
    for (const auto& a : e.ancestors) se->push_back(a.stderr_);
  }
  return fast::factor_values(e);
}

std::string factor_name(std::size_t f) {
  if (f == 0) return "full";
  if (f == 1) return "observer";
  return "ancestors[" + std::to_string(f - 2) + "]";
}

/// float-split's runs per query: its time is their median (the values are deterministic).
constexpr int kFloatSplitRuns = 3;

/// The rows of one deterministic method on one query: its values against the exact ones.
void deterministic_rows(std::vector<ReportRow>& rows, const std::string& case_name, std::size_t qi,
                        const std::string& method, const std::vector<double>& v, const std::vector<double>& exact,
                        double time_s, double exact_time_s, const std::vector<std::string>& failures) {
  for (std::size_t f = 0; f < exact.size(); ++f) {
    ReportRow r;
    r.case_name = case_name;
    r.query = qi;
    r.factor = factor_name(f);
    r.estimator = method;
    r.kind = "deterministic";
    r.exact = exact[f];
    r.mean = f < v.size() ? v[f] : NAN;
    r.mean_signed_error = r.mean - exact[f];
    r.rmse = std::fabs(r.mean_signed_error);
    r.rel_rmse = exact[f] != 0 ? r.rmse / std::fabs(exact[f]) : NAN;
    r.mean_stderr = 0;
    r.empirical_sd = NAN;
    r.time_s = time_s;
    r.exact_time_s = exact_time_s;
    r.failures = failures;
    rows.push_back(r);
  }
}

}  // namespace

Report build_report(const std::vector<std::string>& case_paths, const ReportSettings& s,
                    const std::function<void(long, long)>& progress) {
  std::vector<Case> cases;
  long total = 0;
  for (const auto& p : case_paths) {
    cases.push_back(load_case(p));
    total += long(cases.back().queries.size()) * (2 + long(s.estimators.size() * s.samples.size()));
  }
  Report rep;
  std::vector<ReportRow> det;  // the deterministic rows, after all stochastic ones
  long done = 0;
  for (const Case& c : cases) {
    ExactReference ref(c.scene);
    fast::EmbreeScene rays(c.scene.triangles);
    const fast::TriangleBvh bvh(c.scene.triangles);  // float-split's shadow volumes
    const fast::FastScene fs{c.scene.triangles, rays, &bvh};
    double exact_time = 0;
    for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
      const Query& q = c.queries[qi];
      // The exact factors, once per query.
      const auto t0 = std::chrono::steady_clock::now();
      const ExactQueryResult ex = ref.query(c.kernel, q.x, c.observer, q.ancestors, {});
      const std::vector<double> exact = rounded_factors(ex);
      const double et = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      exact_time += et;
      progress(++done, total);
      // The deterministic methods: float-split (median time of a few runs) and exact itself.
      {
        fast::FloatSplitEstimate fsr;
        std::vector<double> times;
        for (int run = 0; run < kFloatSplitRuns; ++run) {
          fsr = fast::float_split(fs, c.kernel, q.x, c.observer, q.ancestors);
          times.push_back(fsr.estimate.time_s);
        }
        std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
        std::vector<double> se;
        deterministic_rows(det, c.path, qi, "float-split", flat(fsr.estimate, &se), exact, times[times.size() / 2], et,
                           fsr.failures);
        deterministic_rows(det, c.path, qi, "exact", exact, exact, et, et, {});
        progress(++done, total);
      }
      for (const auto& name : s.estimators) {
        auto est = fast::make_estimator(name);
        for (int n : s.samples) {
          std::vector<double> sum(exact.size(), 0), sq(exact.size(), 0), sum_se(exact.size(), 0), sum_v(exact.size(), 0),
              sum_v2(exact.size(), 0);
          double time = 0;
          for (int seed = 0; seed < s.seeds; ++seed) {
            fast::QueryEstimate e = est->estimate(fs, c.kernel, q.x, c.observer, q.ancestors, qi, {n, std::uint64_t(seed)});
            time += e.time_s;
            std::vector<double> se;
            std::vector<double> v = flat(e, &se);
            for (std::size_t f = 0; f < exact.size(); ++f) {
              const double d = v[f] - exact[f];
              sum[f] += d;
              sq[f] += d * d;
              sum_se[f] += se[f];
              sum_v[f] += v[f];
              sum_v2[f] += v[f] * v[f];
            }
          }
          for (std::size_t f = 0; f < exact.size(); ++f) {
            ReportRow r;
            r.case_name = c.path;
            r.query = qi;
            r.factor = factor_name(f);
            r.estimator = name;
            r.samples = n;
            r.seeds = s.seeds;
            r.exact = exact[f];
            r.mean = sum_v[f] / s.seeds;
            r.mean_signed_error = sum[f] / s.seeds;
            r.rmse = std::sqrt(sq[f] / s.seeds);
            r.rel_rmse = exact[f] != 0 ? r.rmse / std::fabs(exact[f]) : NAN;
            r.mean_stderr = sum_se[f] / s.seeds;
            r.empirical_sd = s.seeds > 1 ? std::sqrt(std::max(0.0, (sum_v2[f] - s.seeds * r.mean * r.mean) / (s.seeds - 1))) : NAN;
            r.time_s = time / s.seeds;
            r.exact_time_s = et;
            rep.rows.push_back(r);
          }
          progress(++done, total);
        }
      }
    }
    rep.exact_time_s.push_back({c.path, exact_time / double(c.queries.size())});
  }
  rep.rows.insert(rep.rows.end(), det.begin(), det.end());
  return rep;
}

std::string report_csv(const Report& r) {
  std::ostringstream o;
  o << "case,query,factor,estimator,samples,seeds,exact,mean,mean_signed_error,rmse,rel_rmse,mean_claimed_stderr,"
       "empirical_sd,time_per_query_s,exact_time_per_query_s,kind,failures\n";
  for (const auto& x : r.rows)
    o << '"' << x.case_name << "\"," << x.query << ',' << x.factor << ',' << x.estimator << ',' << x.samples << ','
      << x.seeds << ',' << g17(x.exact) << ',' << g17(x.mean) << ',' << g17(x.mean_signed_error) << ',' << g17(x.rmse)
      << ',' << g17(x.rel_rmse) << ',' << g17(x.mean_stderr) << ',' << g17(x.empirical_sd) << ',' << g17(x.time_s)
      << ',' << g17(x.exact_time_s) << ',' << x.kind << ',' << csv_field(joined(x.failures)) << '\n';
  return o.str();
}

ojson report_json(const Report& r, const ReportSettings& s) {
  ojson j;
  j["seeds"] = s.seeds;
  j["samples"] = s.samples;
  j["estimators"] = s.estimators;
  j["deterministic"] = report_deterministic_methods();
  j["exact_time_per_query_s"] = ojson::object();
  for (const auto& [c, t] : r.exact_time_s) j["exact_time_per_query_s"][c] = number17(t);
  j["rows"] = ojson::array();
  for (const auto& x : r.rows)
    j["rows"].push_back({{"case", x.case_name}, {"query", x.query}, {"factor", x.factor}, {"estimator", x.estimator},
                         {"samples", x.samples}, {"seeds", x.seeds}, {"exact", number17(x.exact)}, {"mean", number17(x.mean)},
                         {"mean_signed_error", number17(x.mean_signed_error)}, {"rmse", number17(x.rmse)},
                         {"rel_rmse", number17(x.rel_rmse)}, {"mean_claimed_stderr", number17(x.mean_stderr)},
                         {"empirical_sd", number17(x.empirical_sd)}, {"time_per_query_s", number17(x.time_s)},
                         {"exact_time_per_query_s", number17(x.exact_time_s)}, {"kind", x.kind},
                         {"failures", x.failures}});
  return j;
}

std::string report_md(const Report& r, const ReportSettings& s) {
  std::ostringstream o;
  o << "# vkd report: error against run time\n\n"
    << "Relative RMSE over " << s.seeds << " seeds, pooled (root mean square) over each case's queries and factors "
    << "with a non-zero exact value; time is wall-clock seconds per query (mean over seeds). The ratio "
    << "RMSE / claimed stderr should be close to 1 for an honest error bar. The gain over mc at equal time is "
    << "sqrt(rmse_mc^2 t_mc / (rmse^2 t)) at the same sample count (the pooled relative RMSE and time "
    << "above). The deterministic methods "
    << "(samples \"-\"), run once per query, follow: float-split (double-precision splitting; its error "
    << "|value - exact| / |exact|, pooled the same way over the queries without failures; time: median "
    << "of " << kFloatSplitRuns << " runs) and exact (the reference: error 0 by definition; time: the exact "
    << "computation, rounding to double included).\n\n";
  for (const auto& [cname, et] : r.exact_time_s) {
    o << "## " << cname << "\n\nExact method: " << g4(et) << " s per query.\n\n";
    o << "| estimator | samples | rel. RMSE | RMSE / claimed stderr | s per query | gain over mc at equal time |\n"
      << "|---|---:|---:|---:|---:|---:|\n";
    struct Pooled {
      double rel = NAN, ratio = NAN, t = NAN;
    };
    auto pooled = [&](const std::string& est, int n) {
      double rel2 = 0, ratio = 0, t = 0;
      int nrel = 0, nratio = 0, nt = 0;
      for (const auto& x : r.rows) {
        if (x.case_name != cname || x.estimator != est || x.samples != n) continue;
        if (std::isfinite(x.rel_rmse)) rel2 += x.rel_rmse * x.rel_rmse, ++nrel;
        if (x.mean_stderr > 0) ratio += x.rmse / x.mean_stderr, ++nratio;
        if (x.factor == "full") t += x.time_s, ++nt;
      }
      return Pooled{nrel ? std::sqrt(rel2 / nrel) : NAN, nratio ? ratio / nratio : NAN, nt ? t / nt : NAN};
    };
    for (const auto& est : s.estimators)
      for (int n : s.samples) {
        const Pooled p = pooled(est, n), mc = pooled("mc", n);
        // sqrt(rmse_mc^2 t_mc / (rmse^2 t)): the error ratio once both run for the same time
        std::string gain = "n/a";
        if (std::isfinite(mc.rel) && std::isfinite(mc.t) && std::isfinite(p.rel) && std::isfinite(p.t))
          gain = p.rel > 0 && p.t > 0 ? g4(std::sqrt(mc.rel * mc.rel * mc.t / (p.rel * p.rel * p.t))) : "inf (error 0)";
        o << "| " << est << " | " << n << " | " << (std::isfinite(p.rel) ? g4(p.rel) : "n/a") << " | "
          << (std::isfinite(p.ratio) ? g4(p.ratio) : "(zero stderr)") << " | " << (std::isfinite(p.t) ? g4(p.t) : "n/a")
          << " | " << gain << " |\n";
      }
    std::string failure_notes;
    for (const auto& m : report_deterministic_methods()) {
      double rel2 = 0, t = 0;
      int nrel = 0, nt = 0;
      std::map<std::size_t, std::string> failed;  // query -> its failures
      for (const auto& x : r.rows) {
        if (x.case_name != cname || x.kind != "deterministic" || x.estimator != m) continue;
        if (x.factor == "full") {
          t += x.time_s, ++nt;
          if (!x.failures.empty()) failed[x.query] = joined(x.failures);
        }
        if (x.failures.empty() && std::isfinite(x.rel_rmse)) rel2 += x.rel_rmse * x.rel_rmse, ++nrel;
      }
      if (!nt) continue;
      std::string rel = nrel ? g4(std::sqrt(rel2 / nrel)) : "n/a";
      if (m == "exact") rel += " (reference)";
      if (!failed.empty()) rel += " (" + std::to_string(failed.size()) + " of " + std::to_string(nt) + " queries failed)";
      o << "| " << m << " | - | " << rel << " | (deterministic) | " << g4(t / nt) << " | - |\n";
      for (const auto& [qi, what] : failed) failure_notes += "- " + m + ", query " + std::to_string(qi) + ": " + what + "\n";
    }
    if (!failure_notes.empty()) o << "\nFailed queries (left out of the pooled error):\n\n" << failure_notes;
    o << "\n";
  }
  return o.str();
}

}  // namespace vkd
