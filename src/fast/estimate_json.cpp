#include "fast/estimate_json.h"

namespace vkd::fast {

ojson estimate_json(const QueryEstimate& e, bool timing) {
  ojson j, a, se;
  j["full"] = number17(e.full.value);
  se["full"] = number17(e.full.stderr_);
  a["full"] = number17(e.area_full);
  if (e.observer) {
    j["observer"] = number17(e.observer->value);
    se["observer"] = number17(e.observer->stderr_);
    a["observer"] = number17(e.area_observer.value_or(0));
    j["ancestors"] = ojson::array();
    se["ancestors"] = ojson::array();
    a["ancestors"] = ojson::array();
    for (std::size_t i = 0; i < e.ancestors.size(); ++i) {
      j["ancestors"].push_back(number17(e.ancestors[i].value));
      se["ancestors"].push_back(number17(e.ancestors[i].stderr_));
      a["ancestors"].push_back(number17(e.area_ancestors[i]));
    }
  }
  j["area"] = a;
  j["stderr"] = se;
  j["samples"] = e.samples;
  if (timing) j["time_s"] = number17(e.time_s);
  return j;
}

}  // namespace vkd::fast
