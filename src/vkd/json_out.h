// json_out.h: JSON output with numbers printed exactly as vkd decides (17 or D digits).
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "vkd/exact_number.h"

namespace vkd {

using ojson = nlohmann::ordered_json;

/// A number token that dump_json() writes verbatim (no quotes): e.g. an MPFR-rounded decimal.
ojson raw_number(const std::string& text);
/// A double printed with 17 significant digits (round-trips).
ojson number17(double v);
/// An exact value: the correctly rounded double with 17 digits (digits == 0), or D digits.
ojson exact_number(const SqrtSum& v, int digits);

/// Serializes, replacing raw_number tokens by their text. Pretty-printed with 2 spaces.
std::string dump_json(const ojson& j);

}  // namespace vkd
