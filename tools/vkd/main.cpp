// vkd: the command-line tool. Thin: each subcommand fills an options struct and calls the library.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <iostream>

#include "command.h"
#include "vkd/atomic_file.h"
#include "vkd/error.h"

namespace vkd::cli {

void print_warnings(const Case& c) {
  for (const auto& w : c.warnings) std::cerr << "vkd: warning: " << w << "\n";
}

std::unique_ptr<tbb::global_control> thread_cap(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
}

std::function<void(long, long)> progress_bar() {
  const bool tty = isatty(2);
  return [tty](long done, long total) {
    if (!tty) return;
    const int w = 40, f = int(w * done / std::max(1L, total));
    std::fprintf(stderr, "\r[%s%s] %ld/%ld", std::string(std::size_t(f), '#').c_str(),
                 std::string(std::size_t(w - f), ' ').c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
}

void emit_json(const ojson& j, const std::string& out) {
  std::string text = dump_json(j) + "\n";
  if (out.empty())
    std::cout << text << std::flush;
  else
    write_file_atomic(out, text);
}

std::string read_file_bytes(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, 0, "cannot open " + what + " file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw input_error(path, 0, "cannot read " + what + " file");
  return ss.str();
}

}  // namespace vkd::cli

int main(int argc, char** argv) {
  vkd::install_interrupt_handlers();
  CLI::App app{"vkd: exact visible kernel domains for photon density estimation"};
  app.require_subcommand(1);
  std::vector<vkd::cli::Command> commands;
  commands.push_back(vkd::cli::add_factor(app));
  commands.push_back(vkd::cli::add_domains(app));
  // --- further subcommands: one line each ------------------------------------------------------
  commands.push_back(vkd::cli::add_estimate(app));
  commands.push_back(vkd::cli::add_check(app));
  commands.push_back(vkd::cli::add_report(app));
  commands.push_back(vkd::cli::add_render(app));
  commands.push_back(vkd::cli::add_stability(app));
  commands.push_back(vkd::cli::add_merge(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "vkd: " << e.what() << "\n" << app.help();
    return 2;
  }
  try {
    for (auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const vkd::InputError& e) {
    std::cerr << "vkd: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vkd: internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}
