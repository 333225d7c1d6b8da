// stability.cpp: the method table and the stability report (see stability.h).
#include "stability/stability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "fast/embree_scene.h"
#include "fast/estimator.h"
#include "fast/float_split.h"
#include "fast/triangle_bvh.h"
#include "vkd/closed_form.h"
#include "vkd/exact_domains.h"
#include "vkd/format.h"

namespace vkd {

namespace {

struct RaysState : MethodState {
  explicit RaysState(const Case& c) : rays(c.scene.triangles) {}
  fast::EmbreeScene rays;
};
struct SplitState : RaysState {  // float-split: the rays and the BVH of its shadow volumes
  explicit SplitState(const Case& c) : RaysState(c), bvh(c.scene.triangles) {}
  fast::TriangleBvh bvh;
};

MethodFactors from_estimate(const fast::QueryEstimate& e) {
  MethodFactors m;
  m.full = e.full.value;
  m.stderr_full = e.full.stderr_;
  if (e.observer) {
    m.observer = e.observer->value;
    m.stderr_observer = e.observer->stderr_;
  }
  for (const auto& a : e.ancestors) {
    m.ancestors.push_back(a.value);
    m.stderr_ancestors.push_back(a.stderr_);
  }
  return m;
}

StabilityMethod stochastic(FactorMethod method) {
  StabilityMethod m{factor_method_name(method), true, [](const Case& c) { return std::make_unique<RaysState>(c); }, {}};
  m.run = [method](const Case& c, MethodState* st, std::size_t qi, const StabilitySettings& s) {
    auto est = fast::make_estimator(method);
    const fast::FastScene fs{c.scene.triangles, static_cast<RaysState*>(st)->rays};
    const Query& q = c.queries[qi];
    return from_estimate(est->estimate(fs, c.kernel, q.x, c.observer, q.ancestors, qi, {s.samples, s.seed}));
  };
  return m;
}

double min_angle_deg(const Case& c, const Vec3& x) {
  long double best = 180;
  for (const Triangle& t : c.scene.triangles) {
    bool out = false;
    for (int m = 0; m < 3 && !out; ++m) {
      const double lo = std::min({t[0][m], t[1][m], t[2][m]}), hi = std::max({t[0][m], t[1][m], t[2][m]});
      out = lo > x[m] + c.kernel.h[m] || hi < x[m] - c.kernel.h[m];
    }
    if (out) continue;
    for (int v = 0; v < 3; ++v) {
      long double a[3], b[3], aa = 0, bb = 0, ab = 0;
      for (int m = 0; m < 3; ++m) {
        a[m] = (long double)t[(v + 1) % 3][m] - t[v][m];
        b[m] = (long double)t[(v + 2) % 3][m] - t[v][m];
        aa += a[m] * a[m];
        bb += b[m] * b[m];
        ab += a[m] * b[m];
      }
      if (aa == 0 || bb == 0) continue;  // degenerate: no angle
      const long double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
      const long double s = std::sqrt(cx * cx + cy * cy + cz * cz);
      if (s == 0) continue;
      best = std::min(best, std::atan2(s, ab) * 180 / 3.14159265358979323846L);
    }
  }
  return double(best);
}

std::string g17(double v) { return format_g(v, 17); }
std::string g3(double v) { return format_g(v, 3); }
std::string csv_field(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string r = "\"";
  for (char ch : s) r += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return r + "\"";
}

}  // namespace

std::vector<StabilityMethod> stability_methods() {
  std::vector<StabilityMethod> v;
  v.push_back({factor_method_name(FactorMethod::ClosedForm), false, {}, [](const Case& c, MethodState*, std::size_t qi, const StabilitySettings&) {
                 MethodFactors m;
                 m.full = closed_form_full(c.scene.triangles, c.kernel, c.queries[qi].x).full;
                 m.full_pieces = long(clipped_pieces(c.scene.triangles, c.kernel, c.queries[qi].x).size());
                 return m;
               }});
  // --- further deterministic methods: one entry each ------------------------------------------
  StabilityMethod fs{factor_method_name(FactorMethod::FloatSplit), false, [](const Case& c) { return std::make_unique<SplitState>(c); }, {}};
  fs.run = [](const Case& c, MethodState* st, std::size_t qi, const StabilitySettings&) {
    const SplitState& ss = *static_cast<SplitState*>(st);
    const fast::FastScene f{c.scene.triangles, ss.rays, &ss.bvh};
    const Query& q = c.queries[qi];
    fast::FloatSplitEstimate r = fast::float_split(f, c.kernel, q.x, c.observer, q.ancestors);
    for (const auto& msg : r.failures)  // an exception inside float-split is counted as one here
      if (msg.rfind("exception: ", 0) == 0) throw std::runtime_error(msg.substr(11));
    MethodFactors m = from_estimate(r.estimate);
    m.full_pieces = long(r.full_pieces);
    return m;
  };
  v.push_back(std::move(fs));
  v.push_back(stochastic(FactorMethod::Mc));
  return v;
}

StabilityReport build_stability(const std::vector<Case>& cases, const std::vector<std::string>& methods,
                                const StabilitySettings& s, const std::function<void(long, long)>& progress) {
  const auto table = stability_methods();
  std::vector<const StabilityMethod*> use;
  for (const auto& n : methods) {
    auto it = std::find_if(table.begin(), table.end(), [&](const StabilityMethod& m) { return m.name == n; });
    if (it == table.end()) throw std::invalid_argument("unknown method '" + n + "'");
    use.push_back(&*it);
  }
  StabilityReport rep;
  rep.methods = methods;
  long total = 0, done = 0;
  for (const Case& c : cases) total += long(c.queries.size());
  for (const Case& c : cases) {
    const std::string cname = std::filesystem::path(c.path).stem().string();
    rep.cases.push_back(cname);
    ExactReference ref(c.scene);
    std::vector<std::unique_ptr<MethodState>> states;
    for (const auto* m : use) states.push_back(m->prepare ? m->prepare(c) : nullptr);
    for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
      const Query& q = c.queries[qi];
      ExactOptions eo;
      eo.keep_pieces = true;
      const ExactQueryResult ex = ref.query(c.kernel, q.x, c.observer, q.ancestors, {}, eo);
      std::vector<std::pair<std::string, double>> exact{{"full", ex.full.factor.to_double()}};
      if (ex.observer) {
        exact.push_back({"observer", ex.observer->factor.to_double()});
        for (std::size_t a = 0; a < ex.ancestors.size(); ++a)
          exact.push_back({"ancestors[" + std::to_string(a) + "]", ex.ancestors[a].factor.to_double()});
      }
      long exact_pieces = 0;
      for (const auto& p : ex.full.pieces) exact_pieces += !p.area.is_zero();
      const double hmin = std::min({c.kernel.h[0], c.kernel.h[1], c.kernel.h[2]});
      const double hmax = std::max({c.kernel.h[0], c.kernel.h[1], c.kernel.h[2]});
      const double plane = 0.75 * std::max({c.kernel.h[0] * c.kernel.h[1], c.kernel.h[1] * c.kernel.h[2], c.kernel.h[0] * c.kernel.h[2]});
      const double dist = std::max({std::fabs(q.x[0]), std::fabs(q.x[1]), std::fabs(q.x[2])}) / hmin;
      const double angle = min_angle_deg(c, q.x);
      for (std::size_t mi = 0; mi < use.size(); ++mi) {
        const StabilityMethod& m = *use[mi];
        MethodFactors got;
        std::string message;
        bool threw = false;
        try {
          got = m.run(c, states[mi].get(), qi, s);
        } catch (const std::exception& e) {
          threw = true;
          message = e.what();
        }
        std::vector<double> vals{got.full}, ses{got.stderr_full};
        if (got.observer) {
          vals.push_back(*got.observer);
          ses.push_back(got.stderr_observer.value_or(0));
          for (std::size_t a = 0; a < got.ancestors.size(); ++a) {
            vals.push_back(got.ancestors[a]);
            ses.push_back(a < got.stderr_ancestors.size() ? got.stderr_ancestors[a] : 0);
          }
        }
        // closed-form computes `full` only; methods with visibility give every factor
        const std::size_t nf = got.observer || threw ? exact.size() : 1;
        for (std::size_t f = 0; f < nf; ++f) {
          StabilityRow r;
          r.case_name = cname;
          r.note = c.note;
          r.method = m.name;
          r.factor = exact[f].first;
          r.query = qi;
          r.exact = exact[f].second;
          r.dist_over_h = dist;
          r.axis_ratio = hmax / hmin;
          r.min_angle_deg = angle;
          r.exact_pieces = exact_pieces;
          if (threw || f >= vals.size()) {
            r.failures.push_back("exception");
            r.message = threw ? message : "missing factor";
            r.value = NAN;
            r.rel_error = NAN;
            rep.rows.push_back(r);
            continue;
          }
          r.value = vals[f];
          r.stderr_ = ses[f];
          const double err = std::fabs(r.value - r.exact);
          r.rel_error = r.exact != 0 ? err / std::fabs(r.exact) : err / plane;
          if (!std::isfinite(r.value)) r.failures.push_back("nan_inf");
          if (r.value < 0) r.failures.push_back("negative");
          if (f == 1 && r.value > vals[0]) r.failures.push_back("observer_gt_full");
          if (f >= 2 && r.value > vals[1]) r.failures.push_back("observer_gt_full");  // ancestor > observer
          if (f == 0 && got.full_pieces) {
            r.method_pieces = *got.full_pieces;
            if (r.method_pieces != exact_pieces) r.failures.push_back("piece_count");
          }
          if (!m.stochastic && std::isfinite(r.value) && !(r.rel_error <= s.tolerance)) r.failures.push_back("over_tolerance");
          if (m.stochastic && std::isfinite(r.value) && err > s.z_limit * r.stderr_ && err > 0) r.failures.push_back("beyond_z");
          rep.rows.push_back(r);
        }
      }
      progress(++done, total);
    }
  }
  return rep;
}

std::string stability_csv(const StabilityReport& r) {
  std::ostringstream o;
  o << "case,query,factor,method,exact,value,stderr,rel_error,failures,exact_pieces,method_pieces,dist_over_h,axis_ratio,"
       "min_angle_deg,message\n";
  for (const auto& w : r.rows) {
    std::string f;
    for (const auto& k : w.failures) f += (f.empty() ? "" : ";") + k;
    o << csv_field(w.case_name) << ',' << w.query << ',' << w.factor << ',' << w.method << ',' << g17(w.exact) << ','
      << g17(w.value) << ',' << g17(w.stderr_) << ',' << g17(w.rel_error) << ',' << f << ',' << w.exact_pieces << ','
      << (w.method_pieces >= 0 ? std::to_string(w.method_pieces) : std::string()) << ',' << g17(w.dist_over_h) << ','
      << g17(w.axis_ratio) << ',' << g17(w.min_angle_deg) << ',' << csv_field(w.message) << '\n';
  }
  return o.str();
}

std::string stability_md(const StabilityReport& r, const StabilitySettings& s) {
  static const std::vector<std::string> kinds = {"nan_inf", "negative", "observer_gt_full", "exception",
                                                 "piece_count", "over_tolerance", "beyond_z"};
  std::ostringstream o;
  o << "# vkd stability\n\n" << r.cases.size() << " cases; deterministic methods fail above a relative error of "
    << g3(s.tolerance) << ", stochastic ones (" << s.samples << " samples, seed " << s.seed << ") beyond "
    << g3(s.z_limit) << " claimed standard errors. Relative errors of factors whose exact value is 0 are "
    << "|value| / (3/4 max h_i h_j).\n\n## Failures by kind\n\n| method | rows | worst rel. error | worst case |";
  for (const auto& k : kinds) o << ' ' << k << " |";
  o << "\n|---|---|---|---|";
  for (std::size_t k = 0; k < kinds.size(); ++k) o << "---|";
  o << '\n';
  for (const auto& m : r.methods) {
    long rows = 0;
    double worst = -1;
    std::string wc;
    std::map<std::string, long> n;
    for (const auto& w : r.rows)
      if (w.method == m) {
        ++rows;
        for (const auto& k : w.failures) ++n[k];
        const double e = std::isnan(w.rel_error) ? INFINITY : w.rel_error;
        if (e > worst) worst = e, wc = w.case_name + " q" + std::to_string(w.query) + " " + w.factor;
      }
    o << "| " << m << " | " << rows << " | " << g3(worst) << " | " << wc << " |";
    for (const auto& k : kinds) o << ' ' << n[k] << " |";
    o << '\n';
  }
  o << "\n## Per case\n";
  for (const auto& cn : r.cases) {
    std::string note;
    for (const auto& w : r.rows)
      if (w.case_name == cn) note = w.note;
    o << "\n### " << cn << "\n\n" << (note.empty() ? "" : note + "\n\n")
      << "| query | factor | method | exact | value | rel. error | failures |\n|---|---|---|---|---|---|---|\n";
    for (const auto& w : r.rows) {
      if (w.case_name != cn) continue;
      std::string f;
      for (const auto& k : w.failures) f += (f.empty() ? "" : ", ") + k;
      if (!w.message.empty()) f += " (" + w.message + ")";
      o << "| " << w.query << " | " << w.factor << " | " << w.method << " | " << g17(w.exact) << " | " << g17(w.value)
        << " | " << g3(w.rel_error) << " | " << f << " |\n";
    }
  }
  return o.str();
}

}  // namespace vkd
