// libFuzzer target: the case-JSON reader. Any input must either parse or be refused with an
// InputError (the CLI's exit 2); every other exception, crash or sanitizer report is a bug.
// Mesh files named by "scene.file" are resolved next to a fixed fake path and do not exist.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vkd/case.h"
#include "vkd/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    vkd::Case c = vkd::parse_case(text, "/nonexistent/fuzz/case.json");
    // what a parsed case promises
    if (c.scene.triangles.empty() || c.queries.empty()) std::abort();
    for (int m = 0; m < 3; ++m)
      if (!(c.kernel.h[m] > 0) || !std::isfinite(c.kernel.h[m])) std::abort();
    for (const auto& t : c.scene.triangles)
      for (const auto& p : t)
        if (!vkd::finite(p)) std::abort();
  } catch (const vkd::InputError&) {
  }
  return 0;
}
