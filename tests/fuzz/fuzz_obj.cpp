// libFuzzer target: the OBJ reader (vkd's own line reader, the OBJ path of scene files). Any input
// must load or be refused with an InputError; loaded scenes have finite vertices and at least
// one triangle. The input is written to a per-process temporary .obj file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vkd/error.h"
#include "vkd/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = [] {
    const char* t = std::getenv("TMPDIR");
    return std::string(t && *t ? t : "/tmp") + "/vkd_fuzz_obj_" + std::to_string(getpid()) + ".obj";
  }();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    vkd::Scene s = vkd::load_mesh(path);
    if (s.triangles.empty()) std::abort();
    for (const auto& t : s.triangles)
      for (const auto& p : t)
        if (!vkd::finite(p)) std::abort();
    if (s.stats.degenerate > s.triangles.size() || s.stats.duplicated >= s.triangles.size()) std::abort();
  } catch (const vkd::InputError&) {
  }
  return 0;
}
