// libFuzzer target: the exact pipeline on random tiny scenes. The bytes choose up to four
// triangles, the estimation point, the half-widths, an observer and two ancestors on a coarse
// dyadic grid (coordinates k/4, k in -8..7, so coincidences, coplanarity, touching and on-face
// configurations are frequent). Asserted invariants: no negative term and a finite rounding;
// observer <= full and ancestors <= observer termwise; an ancestor at the observer gives the
// observer's factor; exact invariance under reversing every triangle's orientation; and
// closed-form (double) within 1e-9 of the exact full factor.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>

#include "vkd/closed_form.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

struct Bytes {
  const std::uint8_t* d;
  std::size_t n, i = 0;
  int next() { return i < n ? d[i++] : 0; }
  double coord() { return ((next() & 15) - 8) / 4.0; }
  Vec3 point() { return {coord(), coord(), coord()}; }
};

bool sane(const SqrtSum& s) {
  for (const auto& [m, c] : s.terms())
    if (m < 1 || c <= 0) return false;
  const double v = s.to_double();
  return std::isfinite(v) && v >= 0;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_exact: invariant violated: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  Bytes b{data, size};
  Scene s;
  const int nt = 1 + b.next() % 4;
  for (int t = 0; t < nt; ++t) s.triangles.push_back({b.point(), b.point(), b.point()});
  const Vec3 x = b.point();
  KernelBox k;
  for (int m = 0; m < 3; ++m) k.h[m] = (1 + (b.next() & 7)) / 4.0;
  const Vec3 y = b.point();
  std::vector<Vec3> anc = {b.point(), y};
  ExactReference ref(s);
  const ExactQueryResult r = ref.query(k, x, y, anc, {});
  if (!sane(r.full.factor) || !sane(r.full.area)) fail("full negative or not finite");
  if (!r.observer || !sane(r.observer->factor)) fail("observer negative or not finite");
  if (!r.observer->factor.termwise_le(r.full.factor)) fail("observer > full");
  if (!r.observer->area.termwise_le(r.full.area)) fail("observer area > full area");
  if (r.ancestors.size() != 2) fail("ancestor count");
  for (const auto& a : r.ancestors) {
    if (!sane(a.factor)) fail("ancestor negative or not finite");
    if (!a.factor.termwise_le(r.observer->factor)) fail("ancestor > observer");
  }
  if (r.ancestors[1].factor != r.observer->factor) fail("ancestor at the observer != observer");
  Scene rev = s;
  for (auto& t : rev.triangles) std::swap(t[1], t[2]);
  ExactReference ref2(rev);
  const ExactQueryResult r2 = ref2.query(k, x, y, anc, {});
  if (r2.full.factor != r.full.factor || r2.observer->factor != r.observer->factor ||
      r2.ancestors[0].factor != r.ancestors[0].factor)
    fail("orientation changes a factor");
  const ClosedForm cf = closed_form_full(s.triangles, k, x);
  const double ex = r.full.factor.to_double();
  if (!(std::fabs(cf.full - ex) <= 1e-9 * std::max(ex, 0.75 * k.h[0] * k.h[1] * 1e-3))) fail("closed-form far from exact");
  return 0;
}
