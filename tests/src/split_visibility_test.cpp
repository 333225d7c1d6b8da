// The templated splitting algorithm instantiated with exact rationals must reproduce the exact
// reference (CGAL Boolean operations) exactly, and in double it must agree closely on benign
// scenes: two independent implementations of the same domains checked against each other.
#include "vkd/piece_finish.h"
#include "vkd/split_visibility.h"

#include <catch2/catch.hpp>
#include <gmpxx.h>

#include <random>

#include "../test_util.h"
#include "vkd/case.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

SqrtSum exact_value(const SplitDomain<mpq_class>& d, bool area) {
  SqrtSum s;
  for (const auto& t : d.terms) {
    const PieceValues<ScaledNorm<mpq_class>> p = finish_piece(t.integral, exact_area_element(t.frame));
    const ScaledNorm<mpq_class>& c = area ? p.area : p.factor;
    if (c.coef > 0) s.add_times_norm(c.coef, c.v.data());
    REQUIRE(c.coef >= 0);
  }
  return s;
}

std::vector<std::size_t> all(const Scene& s) {
  std::vector<std::size_t> r(s.triangles.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = i;
  return r;
}

void compare(const Scene& s, const KernelBox& k, const Vec3& x, const Vec3& y, const std::vector<Vec3>& anc) {
  ExactReference ref(s);
  ExactQueryResult r = ref.query(k, x, y, anc, {});
  SplitVisibility<mpq_class> split(s.triangles, [&](const Vec3&, const Vec3&) { return all(s); });
  SplitResult<mpq_class> q = split.query(k, x, y, anc);
  REQUIRE(exact_value(q.full, false) == r.full.factor);
  REQUIRE(exact_value(q.full, true) == r.full.area);
  CAPTURE(r.observer->factor.to_decimal(20), exact_value(*q.observer, false).to_decimal(20));
  REQUIRE(exact_value(*q.observer, false) == r.observer->factor);
  REQUIRE(exact_value(*q.observer, true) == r.observer->area);
  for (std::size_t j = 0; j < anc.size(); ++j) {
    CAPTURE(j, r.ancestors[j].factor.to_decimal(20), exact_value(q.ancestors[j], false).to_decimal(20));
    REQUIRE(exact_value(q.ancestors[j], false) == r.ancestors[j].factor);
    REQUIRE(exact_value(q.ancestors[j], true) == r.ancestors[j].area);
  }
}

}  // namespace

TEST_CASE("splitting in rationals equals the CGAL reference exactly: default case", "[split]") {
  Case c = load_case(std::string(VKD_SOURCE_DIR) + "/cases/default/case.json");
  for (const auto& q : c.queries) compare(c.scene, c.kernel, q.x, *c.observer, q.ancestors);
}

TEST_CASE("splitting in rationals equals the CGAL reference exactly: random scenes", "[split]") {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int it = 0; it < 6; ++it) {
    Scene s;
    s.triangles = vkd::test::rect_z(-3, 3, -3, 3, 0);
    for (int t = 0; t < 8; ++t) {
      Vec3 c{U(rng) * 0.7, U(rng) * 0.7, 0.2 + (U(rng) + 1)};
      s.triangles.push_back({c + Vec3{U(rng) * 0.4, U(rng) * 0.4, U(rng) * 0.4}, c + Vec3{U(rng) * 0.4, U(rng) * 0.4, U(rng) * 0.4},
                             c + Vec3{U(rng) * 0.4, U(rng) * 0.4, U(rng) * 0.4}});
    }
    CAPTURE(it);
    compare(s, {{0.5, 0.5, 0.5}}, {0, 0, 0}, {U(rng), U(rng), 3}, {{U(rng) * 2, U(rng) * 2, 2.5}});
  }
}

TEST_CASE("splitting in double agrees with the reference on benign cases", "[split]") {
  Case c = load_case(std::string(VKD_SOURCE_DIR) + "/cases/default/case.json");
  ExactReference ref(c.scene);
  auto all_ids = [&](const Vec3&, const Vec3&) { return all(c.scene); };
  SplitVisibility<double> split(c.scene.triangles, all_ids);
  for (const auto& q : c.queries) {
    ExactQueryResult r = ref.query(c.kernel, q.x, c.observer, q.ancestors, {});
    SplitResult<double> d = split.query(c.kernel, q.x, c.observer, q.ancestors);
    auto val = [](const SplitDomain<double>& dom) {
      double F = 0;
      for (const auto& t : dom.terms) F += finish_piece(t.integral, area_element(t.frame)).factor;
      return F;
    };
    REQUIRE(std::fabs(val(d.full) - r.full.factor.to_double()) < 1e-14);
    REQUIRE(std::fabs(val(*d.observer) - r.observer->factor.to_double()) < 1e-14);
    for (std::size_t j = 0; j < q.ancestors.size(); ++j) {
      CAPTURE(j);
      REQUIRE(std::fabs(val(d.ancestors[j]) - r.ancestors[j].factor.to_double()) < 1e-14);
    }
  }
}

TEST_CASE("clip_convex is split_convex's inside part, in rationals and in double", "[split]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::uniform_int_distribution<int> G(-4, 4);  // grid points: vertices on the other's edge lines too
  auto random_convex = [&](bool grid) {
    std::vector<Pt2<double>> pts;
    for (int k = 0; k < 7; ++k) pts.push_back(grid ? Pt2<double>{G(rng) / 4.0, G(rng) / 4.0} : Pt2<double>{U(rng), U(rng)});
    return convex_hull(std::move(pts));
  };
  int cut = 0, empty = 0;
  for (int it = 0; it < 500; ++it) {
    const bool grid = it % 2 == 0;
    const std::vector<Pt2<double>> p = random_convex(grid);
    std::vector<Pt2<double>> s = random_convex(grid);
    const double dx = G(rng) / 2.0, dy = G(rng) / 2.0;  // apart, touching or overlapping
    for (auto& a : s) a = {a[0] + dx, a[1] + dy};
    if (p.size() < 3 || s.size() < 3) continue;
    CAPTURE(it, grid);
    std::vector<std::vector<Pt2<double>>> outside;
    const std::vector<Pt2<double>> in = split_convex(p, s, outside);
    REQUIRE(clip_convex(p, s) == in);
    // The same in rationals, and the inside part's area is the area of p minus its outside pieces.
    auto q = [](const std::vector<Pt2<double>>& r) {
      std::vector<Pt2<mpq_class>> o;
      for (const auto& a : r) o.push_back({mpq_class(a[0]), mpq_class(a[1])});
      return o;
    };
    std::vector<std::vector<Pt2<mpq_class>>> outq;
    const std::vector<Pt2<mpq_class>> inq = split_convex(q(p), q(s), outq);
    const std::vector<Pt2<mpq_class>> cq = clip_convex(q(p), q(s));
    REQUIRE(cq == inq);
    mpq_class rest = ring_area2(q(p));
    for (const auto& o : outq) rest -= ring_area2(o);
    REQUIRE((cq.size() >= 3 ? ring_area2(cq) : mpq_class(0)) == rest);
    if (cq.size() >= 3 && outq.size() > 0) ++cut;
    if (cq.size() < 3) ++empty;
  }
  REQUIRE(cut > 50);  // both outcomes exercised
  REQUIRE(empty > 20);
}
