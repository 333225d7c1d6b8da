// vkd: the command-line tool. Thin: it fills an options struct and calls the library.
#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>

#include "vkd/atomic_file.h"
#include "vkd/case.h"
#include "vkd/closed_form.h"
#include "vkd/error.h"
#include "vkd/exact_domains.h"
#include "vkd/json_out.h"

namespace {

struct FactorOptions {
  std::string case_path;
  std::string method = "exact";
  int digits = 0;          // 0: 17 significant digits (the correctly rounded double)
  std::string sides = "ancestors";  // observer | ancestors
  std::string out;         // optional output file (written atomically); stdout otherwise
};

vkd::ojson exact_area(const vkd::ExactQueryResult& r, int digits) {
  vkd::ojson a;
  a["full"] = vkd::exact_number(r.full.area, digits);
  if (r.observer) {
    a["observer"] = vkd::exact_number(r.observer->area, digits);
    a["ancestors"] = vkd::ojson::array();
    for (const auto& d : r.ancestors) a["ancestors"].push_back(vkd::exact_number(d.area, digits));
  }
  return a;
}

void print_warnings(const vkd::Case& c) {
  for (const auto& w : c.warnings) std::cerr << "vkd: warning: " << w << "\n";
}

void emit(const vkd::ojson& j, const std::string& out) {
  std::string text = vkd::dump_json(j) + "\n";
  if (out.empty())
    std::cout << text << std::flush;
  else
    vkd::write_file_atomic(out, text);
}

int run_factor(const FactorOptions& o) {
  vkd::Case c = vkd::load_case(o.case_path);
  print_warnings(c);
  vkd::ojson j;
  j["method"] = o.method;
  j["queries"] = vkd::ojson::array();
  if (o.method == "exact") {
    vkd::ExactReference ref(c.scene);
    vkd::ExactOptions eo;
    eo.ancestors = o.sides == "ancestors";
    for (const auto& q : c.queries) {
      vkd::ExactQueryResult r = ref.query(c.kernel, q.x, c.observer, q.ancestors, q.photons, eo);
      vkd::ojson jq;
      jq["full"] = vkd::exact_number(r.full.factor, o.digits);
      if (r.observer) {
        jq["observer"] = vkd::exact_number(r.observer->factor, o.digits);
        jq["ancestors"] = vkd::ojson::array();
        for (const auto& d : r.ancestors) jq["ancestors"].push_back(vkd::exact_number(d.factor, o.digits));
      }
      jq["area"] = exact_area(r, o.digits);
      if (!q.photons.empty()) {
        jq["photons"] = vkd::ojson::array();
        for (const auto& p : r.photons)
          jq["photons"].push_back({{"observer_visible", p.observer_visible}, {"ancestor_visible", p.ancestor_visible}});
      }
      jq["skipped"] = r.skipped;
      jq["time_s"] = vkd::number17(r.time_s);
      j["queries"].push_back(jq);
    }
  } else if (o.method == "closed-form") {
    for (const auto& q : c.queries) {
      auto t0 = std::chrono::steady_clock::now();
      vkd::ClosedForm r = vkd::closed_form_full(c.scene.triangles, c.kernel, q.x);
      double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      vkd::ojson jq;
      jq["full"] = vkd::number17(r.full);
      jq["area"] = {{"full", vkd::number17(r.area)}};
      jq["stderr"] = {{"full", vkd::number17(0)}};
      jq["time_s"] = vkd::number17(dt);
      j["queries"].push_back(jq);
    }
  } else {
    throw vkd::InputError("unknown method '" + o.method + "' (exact, closed-form)");
  }
  emit(j, o.out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  vkd::install_interrupt_handlers();
  CLI::App app{"vkd: exact visible kernel domains for photon density estimation"};
  app.require_subcommand(1);
  FactorOptions fo;
  auto* factor = app.add_subcommand("factor", "normalization factors of a case's queries, as JSON");
  factor->add_option("case", fo.case_path, "case file (JSON)")->required();
  factor->add_option("--method", fo.method, "exact | closed-form");
  factor->add_option("--digits", fo.digits, "significant digits of exact values (1..50; default 17)")
      ->check(CLI::Range(1, 50));
  factor->add_option("--sides", fo.sides, "observer: D(y,x) only; ancestors: also V(y,x,a_j) (default)")
      ->check(CLI::IsMember({"observer", "ancestors"}));
  factor->add_option("--out", fo.out, "write the JSON to this file (atomically) instead of stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "vkd: " << e.what() << "\n" << app.help();
    return 2;
  }
  try {
    if (*factor) return run_factor(fo);
  } catch (const vkd::InputError& e) {
    std::cerr << "vkd: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vkd: internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}
