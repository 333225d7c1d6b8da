// case_digest.h: a fingerprint of everything that determines a case's exact factors.
#pragma once
#include <string>

#include "vkd/case.h"

namespace vkd {

/// The version of the exact contract: bumped whenever the exact factors of an unchanged case
/// could change (definitions, rounding). Part of every digest.
inline constexpr const char* kExactContractVersion = "vkd-exact-1";

/// "sha256:" and 64 hex digits: SHA-256 (OpenSSL) of a canonical byte stream of the case's
/// content: kExactContractVersion, the scene's triangles as read (their doubles' bit patterns, in
/// order; not the file name), the kernel half-widths, the observer, and every query with its x,
/// ancestors and photons. Two cases have the same digest iff they have the same content (up to
/// SHA-256 collisions): one vertex moved by one ulp, another h or a query removed changes it.
/// The case's path, note, warnings and expectations ("expect") do not enter.
std::string case_digest(const Case& c);

/// "sha256:" and 64 hex digits: SHA-256 (OpenSSL) of `bytes`.
std::string sha256_digest(const std::string& bytes);

}  // namespace vkd
