// Statistical tests of the fast estimators against the exact reference: unbiasedness (mean over
// 200 seeds within 4 standard errors of the exact factor), honest error bars (mean z^2 over the
// seeds in [0.5, 1.6]), mc-cv exact without occluders, thread-count independence.
#include <catch2/catch.hpp>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "fast/estimate_json.h"
#include "fast/estimator.h"
#include "fast/sample_table.h"
#include "vkd/case.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

struct TestCase {
  std::string name;
  Scene scene;
  KernelBox k;
  Vec3 y;
  std::vector<Query> queries;
};

void quad(std::vector<Triangle>& t, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  t.push_back({a, b, c});
  t.push_back({a, c, d});
}

// A floor z = 0, an observer above and a square occluder between (the analytic shadow case).
TestCase floor_occluder() {
  TestCase c;
  c.name = "floor+occluder";
  quad(c.scene.triangles, {-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0});
  quad(c.scene.triangles, {-0.125, -0.125, 1.5}, {0.125, -0.125, 1.5}, {0.125, 0.125, 1.5}, {-0.125, 0.125, 1.5});
  c.k.h = {0.5, 0.5, 0.5};
  c.y = {0, 0, 3};
  c.queries.push_back({{0, 0, 0}, {{0, 0, -1}, {0.7, 0.3, 2}}, {}, {}});
  c.queries.push_back({{0.3, -0.2, 0.1}, {{-1, 0.5, 1.5}}, {}, {}});
  return c;
}

// A wall standing on a floor (the classic leak under a wall) and a small floating occluder.
TestCase wall_on_floor() {
  TestCase c;
  c.name = "wall on floor";
  quad(c.scene.triangles, {-2, 0, -2}, {2, 0, -2}, {2, 0, 2}, {-2, 0, 2});
  quad(c.scene.triangles, {0.1, 0, -2}, {0.1, 0, 2}, {0.1, 1, 2}, {0.1, 1, -2});
  quad(c.scene.triangles, {-0.3, 0.5, -0.1}, {-0.1, 0.5, -0.1}, {-0.1, 0.5, 0.1}, {-0.3, 0.5, 0.1});
  c.k.h = {0.25, 0.25, 0.25};
  c.y = {-1.5, 1.2, 0.3};
  c.queries.push_back({{0, 0, 0}, {{1, 0.8, 0}, {-0.2, 1.5, 0.05}}, {}, {}});
  c.queries.push_back({{0.05, 0.1, -0.1}, {{-1, 1, 0}}, {}, {}});
  return c;
}

// A random soup of triangles around a floor, seeded (std::mt19937_64 is specified exactly).
TestCase random_soup() {
  TestCase c;
  c.name = "random soup";
  quad(c.scene.triangles, {-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0});
  std::mt19937_64 g(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 40; ++i) {
    Vec3 o{0.6 * u(g), 0.6 * u(g), 0.4 + 0.5 * (u(g) + 1)};
    Triangle t;
    for (auto& v : t) v = o + Vec3{0.25 * u(g), 0.25 * u(g), 0.25 * u(g)};
    c.scene.triangles.push_back(t);
  }
  c.k.h = {0.6, 0.6, 0.6};
  c.y = {0.3, -0.2, 2.5};
  c.queries.push_back({{0, 0, 0}, {{-0.5, 0.8, 2}}, {}, {}});
  c.queries.push_back({{0.2, 0.1, 0.7}, {{0.9, -0.9, 1.8}}, {}, {}});
  return c;
}

// A grazing observer: almost in the floor's plane, behind a low step.
TestCase grazing() {
  TestCase c;
  c.name = "grazing";
  quad(c.scene.triangles, {-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0});
  quad(c.scene.triangles, {-0.6, -1, 0}, {-0.6, 1, 0}, {-0.6, 1, 0.003}, {-0.6, -1, 0.003});
  c.k.h = {0.5, 0.5, 0.5};
  c.y = {-2.5, 0.1, 0.01};
  c.queries.push_back({{0, 0, 0}, {{2, 0, 0.02}}, {}, {}});
  return c;
}

struct Exact {
  std::vector<double> f;  // full, observer, ancestors...
};

std::vector<Exact> exact_factors(const TestCase& c) {
  ExactReference ref(c.scene);
  std::vector<Exact> out;
  for (const auto& q : c.queries) {
    auto r = ref.query(c.k, q.x, c.y, q.ancestors, {});
    Exact e;
    e.f.push_back(r.full.factor.to_double());
    e.f.push_back(r.observer->factor.to_double());
    for (const auto& a : r.ancestors) e.f.push_back(a.factor.to_double());
    out.push_back(e);
  }
  return out;
}

std::vector<fast::Value> values(const fast::QueryEstimate& e) {
  std::vector<fast::Value> v{e.full, *e.observer};
  for (const auto& a : e.ancestors) v.push_back(a);
  return v;
}

// `pilot` > 0: mc-cv's weighted mode (ancestor j of weight j + 1), that pilot and `budget` more.
// `error_bars` false: the mean alone (against the seeds' own spread), not the claimed stderr.
void check_unbiased(const std::string& method, const TestCase& c, int pilot = 0, int budget = 0, bool error_bars = true) {
  const auto exact = exact_factors(c);
  fast::EmbreeScene rays(c.scene.triangles);
  const fast::FastScene fs{c.scene.triangles, rays};
  auto est = fast::make_estimator(method);
  REQUIRE(est);
  const int seeds = 200;
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    const auto& q = c.queries[qi];
    const std::size_t nf = exact[qi].f.size();
    std::vector<double> sum(nf, 0), sum2(nf, 0), z2(nf, 0);
    std::vector<int> zero_se(nf, 0);
    for (int s = 0; s < seeds; ++s) {
      fast::EstimatorSettings set{512, std::uint64_t(s)};
      for (std::size_t j = 0; pilot > 0 && j < q.ancestors.size(); ++j) set.ancestor_weights.push_back(double(j + 1));
      set.ancestor_pilot = pilot;
      set.ancestor_budget = budget;
      auto v = values(est->estimate(fs, c.k, q.x, c.y, q.ancestors, qi, set));
      REQUIRE(v.size() == nf);
      for (std::size_t f = 0; f < nf; ++f) {
        const double e = exact[qi].f[f];
        sum[f] += v[f].value;
        sum2[f] += v[f].value * v[f].value;
        if (!error_bars) continue;
        if (v[f].stderr_ > 0)
          z2[f] += std::pow((v[f].value - e) / v[f].stderr_, 2);
        else {
          ++zero_se[f];
          // a zero stderr claims the exact value
          INFO(method << " " << c.name << " query " << qi << " factor " << f << " seed " << s);
          CHECK(std::fabs(v[f].value - e) <= 1e-12 * std::max(std::fabs(e), 1e-300));
        }
      }
    }
    for (std::size_t f = 0; f < nf; ++f) {
      const double e = exact[qi].f[f];
      const double mean = sum[f] / seeds;
      const double var = std::max(0.0, (sum2[f] - seeds * mean * mean) / (seeds - 1));
      const double se_mean = std::sqrt(var / seeds);
      INFO(method << " " << c.name << " query " << qi << " factor " << f << ": exact " << e << " mean " << mean
                  << " se(mean) " << se_mean << " mean z^2 " << z2[f] / std::max(1, seeds - zero_se[f]));
      if (std::getenv("VKD_STATS"))
        std::printf("%-14s %-15s q%zu f%zu exact %.6g  (mean-exact)/se %+.2f  mean z^2 %.3f%s\n", method.c_str(),
                    c.name.c_str(), qi, f, e, se_mean > 0 ? (mean - e) / se_mean : 0.0,
                    z2[f] / std::max(1, seeds - zero_se[f]), zero_se[f] == seeds ? "  (zero stderr: exact)" : "");
      if (!error_bars) {
        CHECK(std::fabs(mean - e) <= 4 * se_mean + 1e-12 * std::fabs(e));
        continue;
      }
      if (zero_se[f] == seeds) continue;  // checked exactly above
      REQUIRE(zero_se[f] == 0);           // mixed zero/nonzero stderr would be dishonest here
      CHECK(std::fabs(mean - e) <= 4 * se_mean);
      const double mz2 = z2[f] / seeds;
      CHECK(mz2 >= 0.5);
      CHECK(mz2 <= 1.6);
    }
  }
}

}  // namespace

TEST_CASE("stochastic estimators are unbiased with honest stderr on occluded cases", "[fast][statistics]") {
  const std::vector<TestCase> cases = {floor_occluder(), wall_on_floor(), random_soup(), grazing()};
  for (const std::string m : {"mc", "mc-stratified", "mc-cv"})
    for (const auto& c : cases) {
      SECTION(m + " on " + c.name) { check_unbiased(m, c); }
    }
}

TEST_CASE("mc-cv with per-ancestor sample counts (VONOVANA's) is unbiased with honest stderr", "[fast][statistics]") {
  // Every ancestor sampled on what y sees: 256 samples each, no adaptive budget (error bars
  // checked); a pilot of 32 and a budget of 1024 spent by the pilot (the mean alone: the
  // allocation depends on the pilot, and few samples on a rare occlusion underestimate the spread).
  for (const auto& c : {floor_occluder(), wall_on_floor(), random_soup(), grazing()}) {
    SECTION(c.name) { check_unbiased("mc-cv", c, 256, 0); }
    SECTION(c.name + ", pilot and budget: unbiased") { check_unbiased("mc-cv", c, 32, 1024, false); }
  }
}

TEST_CASE("mc-cv is exact with zero stderr when nothing is occluded", "[fast]") {
  TestCase c;
  quad(c.scene.triangles, {-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0});
  quad(c.scene.triangles, {2, -4, 0}, {2, 4, 0}, {2, 4, 3}, {2, -4, 3});  // a wall behind the box: occludes nothing
  c.k.h = {0.5, 0.4, 0.3};
  c.y = {-1, 0.3, 2};
  c.queries.push_back({{0, 0, 0.05}, {{-0.5, 0.5, 1}, {-2, -1, 0.5}}, {}, {}});
  c.queries.push_back({{-0.2, 0.1, 0}, {}, {}, {}});
  const auto exact = exact_factors(c);
  fast::EmbreeScene rays(c.scene.triangles);
  auto est = fast::make_estimator("mc-cv");
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi)
    for (std::uint64_t seed : {0, 1, 7}) {
      auto v = values(est->estimate({c.scene.triangles, rays}, c.k, c.queries[qi].x, c.y, c.queries[qi].ancestors, qi,
                                    {512, seed}));
      REQUIRE(v.size() == exact[qi].f.size());
      for (std::size_t f = 0; f < v.size(); ++f) {
        INFO("query " << qi << " factor " << f);
        CHECK(exact[qi].f[f] > 0);
        CHECK(v[f].stderr_ == 0);
        CHECK(std::fabs(v[f].value - exact[qi].f[f]) <= 1e-12 * exact[qi].f[f]);
      }
    }
}

TEST_CASE("estimates are identical with 1 and 2 threads", "[fast][determinism]") {
  const TestCase c = random_soup();
  fast::EmbreeScene rays(c.scene.triangles);
  for (const auto& m : fast::estimator_names()) {
    auto est = fast::make_estimator(m);
    auto run = [&](int threads) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
      std::string out;
      for (std::size_t qi = 0; qi < c.queries.size(); ++qi)
        out += dump_json(fast::estimate_json(
            est->estimate({c.scene.triangles, rays}, c.k, c.queries[qi].x, c.y, c.queries[qi].ancestors, qi, {4096, 5}), false));
      return out;
    };
    const std::string one = run(1), two = run(2);
    INFO(m);
    CHECK(one == two);
    CHECK(one != run(1).substr(0, 0));  // non-empty
  }
}

TEST_CASE("box_polygons: the double-double pieces' rings in plain double", "[fast]") {
  // random triangles around boxes (crossing faces, edges and corners, inside, outside), plus
  // axis-aligned ones lying on the box planes
  TestCase c = random_soup();
  std::mt19937_64 g(99);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 400; ++i) {
    Vec3 o{u(g), u(g), 0.5 + u(g)};
    Triangle t;
    for (auto& v : t) v = o + Vec3{0.5 * u(g), 0.5 * u(g), 0.5 * u(g)};
    c.scene.triangles.push_back(t);
  }
  quad(c.scene.triangles, {-0.6, -0.6, 0.6}, {0.6, -0.6, 0.6}, {0.6, 0.6, 0.6}, {-0.6, 0.6, 0.6});  // on the top face
  fast::EmbreeScene rays(c.scene.triangles);
  const fast::FastScene fs{c.scene.triangles, rays};
  std::size_t pieces = 0, near_duplicates = 0;
  for (const Vec3 x : {Vec3{0, 0, 0}, Vec3{0.2, 0.1, 0.7}, Vec3{-0.3, 0.45, 0.25}}) {
    const auto dd = fast::box_pieces(fs, c.k, x, false);
    const auto d = fast::box_polygons(fs, c.k, x);
    REQUIRE(d.size() == dd.size());
    for (std::size_t i = 0; i < d.size(); ++i) {
      INFO("piece " << i << " triangle " << dd[i].triangle);
      CHECK(d[i].triangle == dd[i].triangle);
      CHECK(std::fabs(d[i].area - dd[i].area) <= 1e-12 * dd[i].area);
      auto near = [](const Vec3& a, const Vec3& b) {
        return std::fabs(a[0] - b[0]) <= 1e-12 && std::fabs(a[1] - b[1]) <= 1e-12 && std::fabs(a[2] - b[2]) <= 1e-12;
      };
      if (d[i].ring3.size() == dd[i].ring3.size()) {  // the same vertices, in the same order
        for (std::size_t v = 0; v < d[i].ring3.size(); ++v) CHECK(near(d[i].ring3[v], dd[i].ring3[v]));
      } else {  // rounding kept a near-duplicate vertex (a triangle edge through a box corner)
        ++near_duplicates;
        for (const auto& p : d[i].ring3)
          CHECK(std::any_of(dd[i].ring3.begin(), dd[i].ring3.end(), [&](const Vec3& q) { return near(p, q); }));
        for (const auto& p : dd[i].ring3)
          CHECK(std::any_of(d[i].ring3.begin(), d[i].ring3.end(), [&](const Vec3& q) { return near(p, q); }));
      }
      CHECK(near(d[i].ring3[0], dd[i].ring3[0]));  // the fans start at the same vertex
    }
    pieces += d.size();
  }
  CHECK(near_duplicates * 20 <= pieces);
}

TEST_CASE("column_mean_se is mean_se column by column, bit for bit", "[fast]") {
  fast::SampleTable t;
  t.rows = 333;
  t.width = 7;
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-1, 3);
  for (std::size_t i = 0; i < t.rows * t.width; ++i) t.v.push_back(i % 5 == 0 ? 0.0 : u(g));
  const auto all = fast::column_mean_se(t);
  REQUIRE(all.size() == t.width);
  for (std::size_t col = 0; col < t.width; ++col) {
    const fast::MeanSe one = fast::mean_se(0, t.rows, [&](std::size_t r) { return t.at(r, col); });
    CHECK(all[col].mean == one.mean);
    CHECK(all[col].se == one.se);
  }
}
