// error.h: the error types vkd reports to its users.
#pragma once
#include <stdexcept>
#include <string>

namespace vkd {

/// Bad input (a file, a case, an option). The CLI prints what() as one line and exits with 2.
/// The message names the file, and the line where there is one: "FILE:LINE: what is wrong".
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& msg) : std::runtime_error(msg) {}
};

/// Builds "file:line: msg" (line omitted when 0).
InputError input_error(const std::string& file, long line, const std::string& msg);

}  // namespace vkd
