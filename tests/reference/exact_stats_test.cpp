// ExactStats (vkd factor --stats): the engine's work counts against independent counts.
#include <catch2/catch.hpp>

#include <filesystem>

#include "vkd/case.h"
#include "vkd/closed_form.h"
#include "vkd/exact_domains.h"

using namespace vkd;

TEST_CASE("ExactStats: receivers are the triangles with area in B(x); no observer, no shadow work", "[exact]") {
  for (const char* name : {"default", "occlusion", "half", "shutter"}) {
    const Case c = load_case(std::string(VKD_SOURCE_DIR) + "/cases/" + name + "/case.json");
    ExactReference ref(c.scene);
    for (const Query& q : c.queries) {
      CAPTURE(name, q.x[0], q.x[1], q.x[2]);
      // An independent count: the double-double closed form's clipped pieces (with area).
      const std::size_t pieces = clipped_pieces(c.scene.triangles, c.kernel, q.x).size();
      const ExactQueryResult none = ref.query(c.kernel, q.x, std::nullopt, {}, {});
      CHECK(none.stats.receivers == pieces);
      CHECK(none.stats.passes == 0);
      CHECK(none.stats.shadows == 0);
      CHECK(none.stats.arrangements == 0);
      const ExactQueryResult r = ref.query(c.kernel, q.x, c.observer, q.ancestors, {});
      CHECK(r.stats.receivers == pieces);
      CHECK(r.stats.passes <= pieces * (1 + q.ancestors.size()));
      CHECK(r.stats.shadows <= r.stats.candidates);
      CHECK(r.stats.arrangements <= r.stats.passes);
      // A viewpoint that does not see everything casts shadows (a kept shadow may still miss the
      // receiver's part in the box: its cover is larger, so not conversely).
      bool occluded = !(r.observer->area == r.full.area);
      for (const Domain& a : r.ancestors) occluded = occluded || !(a.area == r.observer->area);
      CHECK((!occluded || r.stats.shadows > 0));
      if (r.stats.shadows == 0) CHECK(r.stats.arrangements == 0);
      if (r.stats.arrangements > 0) CHECK(r.stats.curves >= 3 * r.stats.arrangements);
    }
  }
}
