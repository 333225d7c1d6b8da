// choice.h: an option naming one of a library enum's values (--normalize, --light, --reference,
// --coplanar-ancestors), parsed here at the CLI boundary from the library's table of names; the
// library only ever sees the enum. An unknown value is bad input naming the flag (exit 2, one line).
#pragma once
#include <array>
#include <string>
#include <utility>

#include "vkd/error.h"

namespace vkd::cli {

/// "a | b | c": the names of a table, for an option's help text.
template <class E, std::size_t N>
std::string choice_list(const std::array<std::pair<const char*, E>, N>& names) {
  std::string list;
  for (const auto& [name, v] : names) list += (list.empty() ? "" : " | ") + std::string(name);
  return list;
}

template <class E, std::size_t N>
E parse_choice(const std::string& flag, const std::string& value,
               const std::array<std::pair<const char*, E>, N>& names) {
  std::string list;
  for (const auto& [name, v] : names) {
    if (value == name) return v;
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  throw InputError("unknown " + flag + " '" + value + "' (" + list + ")");
}

}  // namespace vkd::cli
