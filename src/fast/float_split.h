// float_split.h: the `float-split` method: the exact reference's polygon splitting and closed
// form, run in double precision (split_visibility.h instantiated with double). Deterministic and
// fast; on stiff geometry it fails, and its failures are counted, never hidden.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "fast/estimator.h"

namespace vkd::fast {

/// The factors of one query, with the failures seen (kinds: "exception: ...", "nan",
/// "negative", "observer > full", "ancestor > observer"). stderr is 0 (deterministic method).
struct FloatSplitEstimate {
  QueryEstimate estimate;
  std::vector<std::string> failures;
  std::size_t pieces = 0;       ///< convex pieces of all domains
  std::size_t full_pieces = 0;  ///< receivers of the full domain (non-empty clipped pieces)
};

FloatSplitEstimate float_split(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                               const std::vector<Vec3>& ancestors);

}  // namespace vkd::fast
