// case.h: a vkd case: scene, kernel box, observer and queries (the JSON case file).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/kernel.h"
#include "vkd/scene.h"

namespace vkd {

/// A photon to validate point-to-point: its position p and its ancestor (previous path vertex).
struct PhotonProbe {
  Vec3 p{}, ancestor{};
};

/// A factor's expected exact value, given in the case file ("expect"): the sum of terms
/// coef * sqrt(radicand), both rational numbers written "p/q" (strings, so no digit is lost).
/// `factor` is "full", "observer" or "ancestors" (then `index` is the ancestor's position).
struct Expectation {
  std::string factor;
  int index = -1;
  std::vector<std::pair<std::string, std::string>> terms;  ///< (coef, radicand)
};

/// One estimation point x with the ancestor positions a_j whose V(y, x, a_j) factors are wanted.
struct Query {
  Vec3 x{};
  std::vector<Vec3> ancestors;
  std::vector<PhotonProbe> photons;
  std::vector<Expectation> expect;  ///< closed forms known for this query (tests, vkd stability)
};

struct Case {
  std::string path;  ///< the case file, for messages
  std::string note;  ///< the case's one-line "note" (what it stresses), may be empty
  Scene scene;
  KernelBox kernel;
  std::optional<Vec3> observer;
  std::vector<Query> queries;
  std::vector<std::string> warnings;  ///< unknown keys and scene warnings
};

/// Reads a case file. Throws InputError naming the file (and the line for JSON syntax errors, the
/// key path for bad values): malformed JSON, a missing or bad scene, h <= 0 or not finite, a query
/// without x, non-finite numbers, ancestors or photons without an observer. Unknown keys are warned.
/// `need_queries` false (vkd render, which does not use them): a case without "queries" is valid.
Case load_case(const std::string& path, bool need_queries = true);
/// The same from the text of a case file; `path` names it in messages and anchors relative mesh paths.
Case parse_case(const std::string& text, const std::string& path, bool need_queries = true);

}  // namespace vkd
