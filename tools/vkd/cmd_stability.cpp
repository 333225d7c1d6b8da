// vkd stability [CASES...] --out DIR: relative error and failures of the non-exact methods against
// the exact factors on stiff cases (default: every case in cases/stiff/). Writes stability.csv,
// stability.md and stability.png (tools/plot_stability.py with /usr/bin/python3), each atomically.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "command.h"
#include "stability/stability.h"
#include "vkd/atomic_file.h"
#include "vkd/error.h"

#ifndef VKD_SOURCE_DIR
#define VKD_SOURCE_DIR "."
#endif

namespace vkd::cli {

namespace {

struct StabilityOptions {
  std::vector<std::string> cases;
  std::string out;
  std::vector<std::string> methods;
  StabilitySettings s;
};

std::vector<std::string> expand(const std::vector<std::string>& args) {
  std::vector<std::string> v;
  for (const auto& a : args) {
    if (std::filesystem::is_directory(a)) {
      std::vector<std::string> d;
      for (const auto& e : std::filesystem::directory_iterator(a))
        if (e.path().extension() == ".json") d.push_back(e.path().string());
      std::sort(d.begin(), d.end());
      if (d.empty()) throw InputError(a + ": no case files (*.json) in this folder");
      v.insert(v.end(), d.begin(), d.end());
    } else {
      v.push_back(a);
    }
  }
  return v;
}

int run_stability(StabilityOptions o) {
  std::vector<std::string> known;
  for (const auto& m : stability_methods()) known.push_back(m.name);
  if (o.methods.empty()) o.methods = known;
  for (const auto& m : o.methods)
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError("unknown method '" + m + "' (" + list + ")");
    }
  if (o.s.samples < 2) throw InputError("--samples must be at least 2");
  if (o.cases.empty()) {
    const std::string local = "cases/stiff";
    o.cases.push_back(std::filesystem::is_directory(local) ? local : std::string(VKD_SOURCE_DIR) + "/cases/stiff");
  }
  // every case is read before anything runs: bad input writes nothing
  std::vector<Case> cases;
  for (const auto& p : expand(o.cases)) {
    cases.push_back(load_case(p));
    print_warnings(cases.back());
  }
  StabilityReport rep = build_stability(cases, o.methods, o.s, progress_bar());
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw InputError(o.out + ": cannot create the output folder: " + ec.message());
  const std::string dir = o.out + "/";
  write_file_atomic(dir + "stability.csv", stability_csv(rep));
  write_file_atomic(dir + "stability.md", stability_md(rep, o.s));
  const char* env = std::getenv("VKD_PLOT_STABILITY_SCRIPT");
  const std::string script = env ? env : std::string(VKD_SOURCE_DIR) + "/tools/plot_stability.py";
  const std::string png = dir + "stability.png", tmp = png + ".tmp." + std::to_string(getpid()) + ".png";
  register_temp(tmp);  // removed by the interrupt handler if the plot is cut short
  // exec: the plot's parent is vkd itself, so it can tell when vkd was interrupted meanwhile
  const std::string cmd = "exec /usr/bin/python3 '" + script + "' '" + dir + "stability.csv' '" + tmp + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0 || std::rename(tmp.c_str(), png.c_str()) != 0) {
    std::remove(tmp.c_str());
    unregister_temp(tmp);
    std::cerr << "vkd: error: the plot failed (" << cmd << "); stability.csv and stability.md are written\n";
    return 1;
  }
  unregister_temp(tmp);
  long failures = 0;
  for (const auto& r : rep.rows) failures += !r.failures.empty();
  std::cerr << "vkd stability: " << cases.size() << " cases, " << rep.rows.size() << " rows, " << failures
            << " with failures; wrote " << dir << "{stability.csv, stability.md, stability.png}\n";
  return 0;
}

}  // namespace

Command add_stability(CLI::App& app) {
  auto o = std::make_shared<StabilityOptions>();
  auto* sub = app.add_subcommand("stability", "relative error and failures of the non-exact methods on stiff cases");
  sub->add_option("cases", o->cases, "case files or folders of them (default: cases/stiff/)");
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option("--methods", o->methods, "methods to judge (default: all of closed-form, mc, ...)");
  sub->add_option("--samples", o->s.samples, "samples per query of the stochastic methods (default 512)");
  sub->add_option("--seed", o->s.seed, "seed of the stochastic methods (default 0)");
  sub->add_option("--tolerance", o->s.tolerance, "relative error above which a deterministic method fails (default 1e-12)")
      ->check(CLI::PositiveNumber);
  return {sub, [o] { return run_stability(*o); }};
}

}  // namespace vkd::cli
