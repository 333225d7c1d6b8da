// estimate_json.h: a fast estimate in the output schema of `vkd factor` (the exact method's
// fields plus "stderr" of the same shape).
#pragma once
#include "fast/estimator.h"
#include "vkd/json_out.h"

namespace vkd::fast {

/// {"full", "observer", "ancestors", "area": {...}, "stderr": {"full", "observer", "ancestors"},
///  "samples", ["time_s"]}. time_s only when `timing` (it is the one field that is not
/// reproducible, so it is left out by default to keep seeded output bit-identical).
ojson estimate_json(const QueryEstimate& e, bool timing);

}  // namespace vkd::fast
