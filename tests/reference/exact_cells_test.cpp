// Tests of the hidden domain and of split_cells (reference/vkd/exact_cells.h), on cases/occlusion:
// exact identities (hidden + observer == full as SqrtSums, cells sum to pieces) and closed forms.
#include <algorithm>
#include <catch2/catch.hpp>

#include <cmath>

#include "vkd/case.h"
#include "vkd/exact_cells.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

Case occlusion() { return load_case(std::string(VKD_SOURCE_DIR) + "/cases/occlusion/case.json"); }

SqrtSum rational(long p, long q) {  // p/q as a SqrtSum (radicand 1)
  SqrtSum s;
  s.add(mpq_class(p, q), mpq_class(1));
  return s;
}

SqrtSum sum(const SqrtSum& a, const SqrtSum& b) {
  SqrtSum s = a;
  s.add(b);
  return s;
}

ExactQueryResult run(const ExactReference& ref, const Case& c, std::size_t qi, bool hidden, bool keep) {
  ExactOptions o;
  o.keep_pieces = keep;
  o.hidden = hidden;
  const Query& q = c.queries[qi];
  return ref.query(c.kernel, q.x, c.observer, q.ancestors, q.photons, o);
}

// A query of a scene built in the test, with the hidden domain and the pieces kept.
ExactQueryResult run_kept(const ExactReference& ref, const KernelBox& k, const Vec3& x, const Vec3& y,
                          const std::vector<Vec3>& ancestors) {
  ExactOptions o;
  o.keep_pieces = true;
  o.hidden = true;
  return ref.query(k, x, y, ancestors, {}, o);
}

}  // namespace

TEST_CASE("hidden + observer == full, exactly, on an occluded case", "[reference][hidden]") {
  Case c = occlusion();
  ExactReference ref(c.scene);
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    ExactQueryResult r = run(ref, c, qi, true, true);
    REQUIRE(r.observer);
    REQUIRE(r.hidden);
    CHECK(sum(r.hidden->area, r.observer->area) == r.full.area);
    CHECK(sum(r.hidden->factor, r.observer->factor) == r.full.factor);
    CHECK_FALSE(r.hidden->area.is_zero());  // both queries have occlusion
    // the pieces sum exactly to the domain
    SqrtSum a, f;
    for (const auto& p : r.hidden->pieces) {
      a.add(p.area);
      f.add(p.kernel_integral);
      CHECK(p.exact);
    }
    CHECK(a == r.hidden->area);
    CHECK(f == r.hidden->factor);
  }
}

TEST_CASE("hidden domain of query 0 in closed form", "[reference][hidden]") {
  // Shadow |x|, |y| <= 1/4 and the strip x in [3/8, 1/2] behind the wall (tests/tools/occlusion_closed_form.py).
  Case c = occlusion();
  ExactReference ref(c.scene);
  ExactQueryResult r = run(ref, c, 0, true, false);
  REQUIRE(r.hidden);
  CHECK(r.hidden->area == rational(3, 8));
  CHECK(r.hidden->factor == rational(99, 1024));
  CHECK(r.hidden->pieces.empty());  // keep_pieces was off
}

TEST_CASE("the hidden flag changes no other result", "[reference][hidden]") {
  Case c = occlusion();
  ExactReference ref(c.scene);
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    ExactQueryResult a = run(ref, c, qi, false, false), b = run(ref, c, qi, true, true);
    CHECK_FALSE(a.hidden);
    CHECK(a.full.factor == b.full.factor);
    CHECK(a.observer->factor == b.observer->factor);
    CHECK(a.observer->area == b.observer->area);
    REQUIRE(a.ancestors.size() == b.ancestors.size());
    for (std::size_t j = 0; j < a.ancestors.size(); ++j) CHECK(a.ancestors[j].factor == b.ancestors[j].factor);
  }
}

TEST_CASE("split_cells: cells partition every piece exactly, non-convex pieces and holes become triangles",
          "[reference][cells]") {
  Case c = occlusion();
  ExactReference ref(c.scene);
  std::size_t triangulated = 0, with_holes = 0;
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    ExactQueryResult r = run(ref, c, qi, true, true);
    std::vector<Domain*> ds = {&r.full, &*r.observer, &*r.hidden};
    for (auto& d : r.ancestors) ds.push_back(&d);
    for (Domain* d : ds) {
      split_cells(*d, c.kernel, c.queries[qi].x);
      SqrtSum da, df;
      for (const auto& p : d->pieces) {
        REQUIRE_FALSE(p.cells.empty());
        SqrtSum a, f;
        for (const auto& cell : p.cells) {
          a.add(cell.area);
          f.add(cell.kernel_integral);
          CHECK(cell.ring.size() >= 3);
        }
        CHECK(a == p.area);
        CHECK(f == p.kernel_integral);
        da.add(a);
        df.add(f);
        if (p.cells.size() > 1) {
          ++triangulated;
          for (const auto& cell : p.cells) CHECK(cell.ring.size() == 3);
        }
        if (p.rings.size() > 1) ++with_holes;
      }
      CHECK(da == d->area);
      CHECK(df == d->factor);
    }
  }
  CHECK(triangulated > 0);  // the case exercises the triangulation ...
  CHECK(with_holes > 0);    // ... and pieces with holes (query 1)
}

TEST_CASE("split_cells refuses pieces without exact geometry", "[reference][cells]") {
  Domain d;
  d.pieces.emplace_back();
  KernelBox k;
  k.h = {1, 1, 1};
  CHECK_THROWS_AS(split_cells(d, k, {0, 0, 0}), std::logic_error);
}

TEST_CASE("checkerboard occluders: shadows touching at vertices, hidden area in closed form, exact cells",
          "[reference][cells][hidden]") {
  // Floor z = 0; squares of side 1/16 on a checkerboard at z = 3/2; observer (0, 0, 3): each shadow
  // is the square of side 1/8 below (scale 2), neighbouring shadows touch only at corners, so the
  // visible floor pieces have holes that touch each other and the hidden set is n squares of 1/64.
  Scene s;
  s.triangles.push_back({{{-4, -4, 0}, {4, -4, 0}, {4, 4, 0}}});
  s.triangles.push_back({{{-4, -4, 0}, {4, 4, 0}, {-4, 4, 0}}});
  const double a = 1.0 / 16;
  long n = 0;
  for (int i = -4; i < 4; ++i)
    for (int j = -4; j < 4; ++j)
      if ((i + j) % 2 == 0 && (i * 7 + j * 3) % 5 != 0) {  // a checkerboard with some squares left out
        const double x0 = i * a, y0 = j * a;
        s.triangles.push_back({{{x0, y0, 1.5}, {x0 + a, y0, 1.5}, {x0 + a, y0 + a, 1.5}}});
        s.triangles.push_back({{{x0, y0, 1.5}, {x0 + a, y0 + a, 1.5}, {x0, y0 + a, 1.5}}});
        ++n;
      }
  ExactReference ref(s);
  KernelBox k;
  k.h = {0.5, 0.5, 0.5};
  ExactQueryResult r = run_kept(ref, k, {0, 0, 0}, {0, 0, 3}, {{0, 0, 3}});
  REQUIRE(r.hidden);
  CHECK(r.hidden->area == rational(n, 64));
  CHECK(r.observer->area == rational(64 - n, 64));
  CHECK(sum(r.hidden->factor, r.observer->factor) == r.full.factor);
  CHECK(r.ancestors[0].factor == r.observer->factor);
  // The visible floor touches itself at the shadows' corners. The exact engine's arrangement
  // gives each connected open region its own piece (regions that touch only at a vertex are
  // separate pieces); Polygon_set_2 used to give one piece with touching holes. Either way the
  // cells must sum exactly to the pieces and the pieces to the domain.
  for (Domain* d : {&r.full, &*r.observer, &*r.hidden, &r.ancestors[0]}) {
    split_cells(*d, k, {0, 0, 0});
    SqrtSum da, df, pa, pf;
    for (const auto& p : d->pieces) {
      pa.add(p.area);
      pf.add(p.kernel_integral);
      for (const auto& cell : p.cells) {
        da.add(cell.area);
        df.add(cell.kernel_integral);
      }
    }
    CHECK(da == d->area);
    CHECK(df == d->factor);
    CHECK(pa == d->area);
    CHECK(pf == d->factor);
  }
  CHECK(r.observer->pieces.size() > 1);
}

TEST_CASE("a shadow inside the receiver is a hole of the visible piece; its cells sum exactly", "[reference][cells]") {
  // Floor z = 0 (one triangle), a square occluder of side 1/4 at z = 1 above the centre, outside
  // the box (half-widths 1, 1, 1/2), observer (0, 0, 2): the shadow is the square of side 1/2
  // (scale 2), strictly inside the floor's part in the box (side 2).
  Scene s;
  s.triangles.push_back({{{-10, -10, 0}, {10, -10, 0}, {0, 10, 0}}});
  const double a = 0.125;
  s.triangles.push_back({{{-a, -a, 1}, {a, -a, 1}, {a, a, 1}}});
  s.triangles.push_back({{{-a, -a, 1}, {a, a, 1}, {-a, a, 1}}});
  ExactReference ref(s);
  KernelBox k;
  k.h = {1, 1, 0.5};
  ExactQueryResult r = run_kept(ref, k, {0, 0, 0}, {0, 0, 2}, {});
  CHECK(r.hidden->area == rational(1, 4));
  CHECK(r.observer->area == rational(4 * 4 - 1, 4));
  bool holes = false;
  for (const auto& p : r.observer->pieces) holes = holes || p.rings.size() > 1;
  CHECK(holes);
  split_cells(*r.observer, k, {0, 0, 0});
  SqrtSum df;
  for (const auto& p : r.observer->pieces)
    for (const auto& cell : p.cells) df.add(cell.kernel_integral);
  CHECK(df == r.observer->factor);
}
