#include "vkd/error.h"

namespace vkd {

InputError input_error(const std::string& file, long line, const std::string& msg) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": " + msg;
  return InputError(s);
}

}  // namespace vkd
