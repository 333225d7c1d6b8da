#include "vkd/atomic_file.h"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <unistd.h>

namespace vkd {

namespace {
constexpr int kMaxTemps = 64;
char g_temps[kMaxTemps][4096];
volatile sig_atomic_t g_used[kMaxTemps];
std::mutex g_mutex;

void on_signal(int sig) {
  for (int i = 0; i < kMaxTemps; ++i)
    if (g_used[i]) unlink(g_temps[i]);
  const char* msg = sig == SIGINT ? "vkd: interrupted (SIGINT); no partial output was left\n"
                                  : "vkd: terminated (SIGTERM); no partial output was left\n";
  ssize_t ignored = write(2, msg, std::strlen(msg));
  (void)ignored;
  _exit(128 + sig);
}
}  // namespace

void register_temp(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (int i = 0; i < kMaxTemps; ++i)
    if (!g_used[i]) {
      std::snprintf(g_temps[i], sizeof g_temps[i], "%s", path.c_str());
      g_used[i] = 1;
      return;
    }
}

void unregister_temp(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (int i = 0; i < kMaxTemps; ++i)
    if (g_used[i] && path == g_temps[i]) g_used[i] = 0;
}

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  std::string tmp = path + ".tmp." + std::to_string(getpid());
  register_temp(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      unregister_temp(tmp);
      throw std::runtime_error(path + ": cannot write");
    }
    out << content;
    out.flush();
    if (!out) {
      unregister_temp(tmp);
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    unregister_temp(tmp);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": rename failed");
  }
  unregister_temp(tmp);
}

}  // namespace vkd
