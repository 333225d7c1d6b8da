// vkd report CASE.json... --out DIR [--seeds R]: error against run time of the fast estimators,
// judged by the exact factors, with the deterministic float-split and exact as one point each.
// Writes report.csv, report.json, report.md and error_vs_time.png (by tools/plot_report.py with
// /usr/bin/python3), each atomically.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "command.h"
#include "report/error_report.h"
#include "vkd/atomic_file.h"
#include "vkd/error.h"

#ifndef VKD_SOURCE_DIR
#define VKD_SOURCE_DIR "."
#endif

namespace vkd::cli {

namespace {

struct ReportOptions {
  std::vector<std::string> cases;
  std::string out;
  ReportSettings s;
  int threads = 0;
};

int run_report(ReportOptions o) {
  if (o.s.seeds < 2) throw InputError("--seeds must be at least 2");
  for (int n : o.s.samples)
    if (n < 2) throw InputError("--samples must be at least 2");
  const auto threads = thread_cap(o.threads);
  Report rep = build_report(o.cases, o.s, progress_bar());
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) throw InputError(o.out + ": cannot create the output folder: " + ec.message());
  const std::string dir = o.out + "/";
  write_file_atomic(dir + "report.csv", report_csv(rep));
  write_file_atomic(dir + "report.json", dump_json(report_json(rep, o.s)) + "\n");
  write_file_atomic(dir + "report.md", report_md(rep, o.s));
  const char* env = std::getenv("VKD_PLOT_SCRIPT");
  const std::string script = env ? env : std::string(VKD_SOURCE_DIR) + "/tools/plot_report.py";
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "report.json' '" + dir + "error_vs_time.png'";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "vkd: error: the plot failed (" << cmd << "); report.csv, report.json and report.md are written\n";
    return 1;
  }
  std::cerr << "vkd report: wrote " << dir << "{report.csv, report.json, report.md, error_vs_time.png}\n";
  return 0;
}

}  // namespace

Command add_report(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* sub = app.add_subcommand("report", "error against run time of the fast estimators, judged by the exact factors");
  sub->add_option("cases", o->cases, "case files (JSON)")->required();
  sub->add_option("--out", o->out, "output folder")->required();
  sub->add_option("--seeds", o->s.seeds, "seeds per point (default 32)");
  sub->add_option("--samples", o->s.samples, "sample counts (default 16 64 256 1024 4096 16384)");
  sub->add_option("--threads", o->threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  return {sub, [o] { return run_report(*o); }};
}

}  // namespace vkd::cli
