// command.h: how the vkd CLI's subcommands plug in. Each cmd_*.cpp adds one subcommand: it fills
// an options struct from the command line and calls the library.
#pragma once
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "vkd/case.h"
#include "vkd/json_out.h"
#include "vkd/shard.h"

namespace vkd::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  ///< returns the exit code; throws InputError for bad input (exit 2)
};

/// Prints the case's warnings (unknown keys, degenerate or duplicated triangles) to stderr.
void print_warnings(const Case& c);
/// A progress callback (done, total) that draws a bar on stderr when it is a terminal, else nothing.
std::function<void(long, long)> progress_bar();
/// The --threads cap: at most `threads` TBB workers while the returned object lives; 0 (the
/// default) leaves TBB's default (all cores).
std::unique_ptr<tbb::global_control> thread_cap(int threads);
/// Writes JSON to `out` atomically, or to stdout when `out` is empty.
void emit_json(const ojson& j, const std::string& out);
/// The --shard option: parse_shard(text), or no shard when the option was not given (empty).
inline Shard shard_option(const std::string& text) { return text.empty() ? Shard{} : parse_shard(text, "--shard"); }
/// The bytes of a file. Throws InputError naming it ("cannot open WHAT file") when unreadable.
std::string read_file_bytes(const std::string& path, const std::string& what = "input");

Command add_factor(CLI::App& app);
Command add_domains(CLI::App& app);
// --- further subcommands: one declaration each ---------------------------------------------
Command add_estimate(CLI::App& app);
Command add_check(CLI::App& app);
Command add_report(CLI::App& app);
Command add_render(CLI::App& app);
Command add_stability(CLI::App& app);
Command add_merge(CLI::App& app);

}  // namespace vkd::cli
