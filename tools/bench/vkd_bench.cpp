// vkd_bench: benchmarks of the fast estimators, printed, never asserted.
//   vkd_bench [SOURCE_DIR] [SHARED_DIR] [sponza-sets | sponza-hidden | sponza-image | closed-form | rays]
// 1. mc at 512 samples against raw rtcOccluded1 throughput on the same rays (one thread).
// 2. mc-cv against mc: relative RMSE at equal run time on occluded cases (64 seeds).
// 3. closed-form triangle integrals per second on one core (alone: vkd_bench SRC SHARED closed-form).
// 4. exact against mc (512 samples): time per query on cases/default and on Sponza.
// 7. (sponza-hidden alone) what hides the receivers of the three Sponza sets, sampled with rays.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <numeric>
#include <optional>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "fast/counter_rng.h"
#include "fast/embree_scene.h"
#include "fast/estimator.h"
#include "fast/float_split.h"
#include "fast/triangle_bvh.h"
#include "fast/surface_sampler.h"
#include "vkd/case.h"

#include <nlohmann/json.hpp>
#include "vkd/closed_form.h"
#include "vkd/closed_form_fast.h"
#include "vkd/exact_domains.h"

using namespace vkd;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<double> flat(const fast::QueryEstimate& e) {
  std::vector<double> v{e.full.value};
  if (e.observer) {
    v.push_back(e.observer->value);
    for (const auto& a : e.ancestors) v.push_back(a.value);
  }
  return v;
}

std::vector<double> flat_exact(const ExactQueryResult& r) {
  std::vector<double> v{r.full.factor.to_double()};
  if (r.observer) {
    v.push_back(r.observer->factor.to_double());
    for (const auto& a : r.ancestors) v.push_back(a.factor.to_double());
  }
  return v;
}

// 1. The estimator's time against the time of its own rays alone. Each of the three timings
// (mc, its rays through EmbreeScene::visible, the same rays by raw rtcOccluded1) is the
// minimum over `rounds` interleaved rounds, so that a busy machine slows all three alike.
void bench_rays(const Case& c) {
  fast::EmbreeScene rays(c.scene.triangles);
  auto mc = fast::make_estimator("mc");
  const int reps = 400, N = 512, rounds = 3;
  double t_mc = 0, t_filtered = 0, t_raw = 0;
  long nrays = 0, hits_f = 0, hits_r = 0;
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    const Query& q = c.queries[qi];
    // The same rays: the same sample points (mc's streams on mc's polygons, box_polygons), y
    // first, ancestors where y sees (mc also skips points whose piece is edge-on from y).
    std::vector<std::pair<Vec3, Vec3>> segs;
    std::vector<std::size_t> own;
    const auto pieces = fast::box_polygons({c.scene.triangles, rays}, c.kernel, q.x);
    const fast::SurfaceSampler sm(pieces);
    for (int s = 0; s < reps; ++s)
      for (int i = 0; i < N; ++i) {
        auto p = sm.map(fast::uniform01(s, qi, 0, i), fast::uniform01(s, qi, 1, i));
        const Vec3 P = q.x + p.local;
        const std::size_t t = pieces[p.piece].triangle;
        segs.push_back({*c.observer, P});
        own.push_back(t);
        if (rays.visible(*c.observer, P, t))
          for (const auto& a : q.ancestors) segs.push_back({a, P}), own.push_back(t);
      }
    nrays += long(segs.size());
    double m_mc = HUGE_VAL, m_f = HUGE_VAL, m_r = HUGE_VAL;
    for (int round = 0; round < rounds; ++round) {
      auto t0 = Clock::now();
      for (int s = 0; s < reps; ++s)
        mc->estimate({c.scene.triangles, rays}, c.kernel, q.x, c.observer, q.ancestors, qi, {N, std::uint64_t(s)});
      m_mc = std::min(m_mc, since(t0));
      long hf = 0, hr = 0;
      t0 = Clock::now();
      for (std::size_t r = 0; r < segs.size(); ++r) hf += !rays.visible(segs[r].first, segs[r].second, own[r]);
      m_f = std::min(m_f, since(t0));
      t0 = Clock::now();
      for (const auto& sg : segs) hr += rays.occluded_raw(sg.first, sg.second);
      m_r = std::min(m_r, since(t0));
      hits_f = round == 0 ? hits_f + hf : hits_f;
      hits_r = round == 0 ? hits_r + hr : hits_r;
    }
    t_mc += m_mc, t_filtered += m_f, t_raw += m_r;
  }
  std::printf("[1] mc, 512 samples, one thread, %s: %.3g s per query; its %ld rays (one at a time, as mc casts them): "
              "raw rtcOccluded1 %.3g Mrays/s (%.3g s), with the filter %.3g Mrays/s (%.3g s); min of %d rounds\n",
              c.path.c_str(), t_mc / (reps * c.queries.size()), nrays, nrays / t_raw * 1e-6, t_raw, nrays / t_filtered * 1e-6,
              t_filtered, rounds);
  std::printf("    fraction of mc time in raw rays %.2f (raw rtcOccluded1 on the same rays, no filter: t_raw / t_mc); "
              "fraction in filtered ray queries %.2f (EmbreeScene::visible: t_filtered / t_mc); raw hits %ld, filtered hits %ld\n",
              t_raw / t_mc, t_filtered / t_mc, hits_r, hits_f);
}

// 2. mc-cv against mc at equal time.
void bench_cv(const Case& c) {
  fast::EmbreeScene rays(c.scene.triangles);
  ExactReference ref(c.scene);
  auto mc = fast::make_estimator("mc"), cv = fast::make_estimator("mc-cv");
  const int seeds = 64;
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    const Query& q = c.queries[qi];
    const auto ex = flat_exact(ref.query(c.kernel, q.x, c.observer, q.ancestors, {}));
    auto timed = [&](const fast::Estimator& e, int n, double& secs) {
      std::vector<double> se2(ex.size(), 0);
      auto t0 = Clock::now();
      for (int s = 0; s < seeds; ++s) {
        auto v = flat(e.estimate({c.scene.triangles, rays}, c.kernel, q.x, c.observer, q.ancestors, qi, {n, std::uint64_t(s)}));
        for (std::size_t f = 0; f < ex.size(); ++f) se2[f] += std::pow((v[f] - ex[f]) / ex[f], 2);
      }
      secs = since(t0) / seeds;
      for (auto& x : se2) x = std::sqrt(x / seeds);
      return se2;
    };
    double t_mc, t_cv;
    auto r_mc = timed(*mc, 512, t_mc);
    timed(*cv, 512, t_cv);
    const int n_cv = std::max(2, int(512 * t_mc / t_cv));
    auto r_cv = timed(*cv, n_cv, t_cv);
    for (std::size_t f = 1; f < ex.size(); ++f)
      std::printf("[2] %s q%zu %s: mc (512, %.3g s) rel RMSE %.3g; mc-cv (%d samples, %.3g s) rel RMSE %.3g; ratio %.2f\n",
                  c.path.c_str(), qi, f == 1 ? "observer" : ("ancestors[" + std::to_string(f - 2) + "]").c_str(), t_mc,
                  r_mc[f], n_cv, t_cv, r_cv[f], r_mc[f] / r_cv[f]);
  }
}

// 3. Closed-form integrals of triangles (clipped by the box) per second, one core.
void bench_closed_form() {
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Triangle> tris(200000);
  for (auto& t : tris) {
    Vec3 o{0.8 * u(g), 0.8 * u(g), 0.8 * u(g)};
    for (auto& v : t) v = o + Vec3{0.3 * u(g), 0.3 * u(g), 0.3 * u(g)};
  }
  KernelBox k;
  k.h = {1, 1, 1};
  double sum = 0;
  // rounds of 200000 triangles: the fastest round and the median (a shared machine's other work
  // slows some rounds; the fastest is the code's own speed)
  const int reps = 9;
  std::vector<double> rounds;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    sum += closed_form_full(tris, k, {0, 0, 0}).full;
    rounds.push_back(since(t0));
  }
  const double t = std::accumulate(rounds.begin(), rounds.end(), 0.0);
  std::sort(rounds.begin(), rounds.end());
  std::printf("[3] closed-form: %.3g million triangle integrals per second on one core (fastest of %d rounds; median "
              "%.3g; clipping included; %zu triangles per round, checksum %.6g)\n",
              tris.size() / rounds.front() * 1e-6, reps, tris.size() / rounds[reps / 2] * 1e-6, tris.size(), sum);
  auto t0 = Clock::now();
  // the double-double fallback: the triangles whose fast-path bound proves nothing, timed alone
  std::vector<Triangle> dd;
  std::size_t empty = 0;
  for (const auto& tr : tris) {
    double f, a;
    const FastPiece r = fast_closed_form_piece(tr, k, {0, 0, 0}, f, a);
    if (r == FastPiece::Undecided) dd.push_back(tr);
    empty += r == FastPiece::Empty;
  }
  double t_dd = 0;
  if (!dd.empty()) {
    t0 = Clock::now();
    const int dd_reps = int(std::max<std::size_t>(1, 20000 / dd.size()));
    for (int r = 0; r < dd_reps; ++r) sum += closed_form_full(dd, k, {0, 0, 0}).full;
    t_dd = since(t0) / dd_reps;
  }
  std::printf("    fast path %zu, empty %zu, double-double fallback %zu triangles (%.2g%%): %.3g million per second, "
              "%.2g%% of the time\n",
              tris.size() - dd.size() - empty, empty, dd.size(), 100.0 * dd.size() / tris.size(),
              dd.empty() ? 0.0 : dd.size() / t_dd * 1e-6, 100 * t_dd * reps / t);
}

// 4. Exact against mc at 512 samples, time per query.
void bench_exact_vs_mc(const Case& c, const std::string& label) {
  fast::EmbreeScene rays(c.scene.triangles);
  auto t0 = Clock::now();
  ExactReference ref(c.scene);
  const double t_build = since(t0);
  auto mc = fast::make_estimator("mc");
  double t_ex = 0, t_mc = 0;
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    const Query& q = c.queries[qi];
    t0 = Clock::now();
    ref.query(c.kernel, q.x, c.observer, q.ancestors, {});
    t_ex += since(t0);
    std::printf("    %s query %zu: exact %.3g s\n", label.c_str(), qi, since(t0));
    t0 = Clock::now();
    for (int s = 0; s < 20; ++s)
      mc->estimate({c.scene.triangles, rays}, c.kernel, q.x, c.observer, q.ancestors, qi, {512, std::uint64_t(s)});
    t_mc += since(t0) / 20;
  }
  const double n = double(c.queries.size());
  std::printf("[4] %s (%zu triangles, %zu queries): exact %.3g s per query, mc(512) %.3g s per query, ratio %.0f "
              "(exact AABB tree build %.3g s)\n",
              label.c_str(), c.scene.triangles.size(), c.queries.size(), t_ex / n, t_mc / n, t_ex / t_mc, t_build);
}

// 5. The remaining float/double effects of visibility on grazing configurations: mc with many
// samples (8 seeds x 2^18) against the exact factor; |z| well below 4 means no visible bias.
void bench_grazing() {
  for (double height : {1e-2, 1e-4, 1e-6}) {
    Case c;
    c.path = "grazing";
    auto quad = [&](Vec3 a, Vec3 b, Vec3 cc, Vec3 d) {
      c.scene.triangles.push_back({a, b, cc});
      c.scene.triangles.push_back({a, cc, d});
    };
    quad({-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0});
    // a low step whose shadow edge crosses the box
    quad({-0.6, -1, 0}, {-0.6, 1, 0}, {-0.6, 1, 0.3 * height}, {-0.6, -1, 0.3 * height});
    c.kernel.h = {0.5, 0.5, 0.5};
    c.observer = Vec3{-2.5, 0.1, height};
    c.queries.push_back({{0, 0, 0}, {Vec3{2, 0, 2 * height}}, {}, {}});
    fast::EmbreeScene rays(c.scene.triangles);
    ExactReference ref(c.scene);
    const auto ex = flat_exact(ref.query(c.kernel, c.queries[0].x, c.observer, c.queries[0].ancestors, {}));
    for (const std::string m : {"mc", "mc-cv"}) {
      auto est = fast::make_estimator(m);
      const int seeds = 8, n = 1 << 18;
      std::vector<double> mean(ex.size(), 0), var(ex.size(), 0);
      for (int sd = 0; sd < seeds; ++sd) {
        auto e = est->estimate({c.scene.triangles, rays}, c.kernel, c.queries[0].x, c.observer, c.queries[0].ancestors, 0,
                               {n, std::uint64_t(sd)});
        std::vector<double> v = flat(e), se{e.full.stderr_, e.observer->stderr_, e.ancestors[0].stderr_};
        for (std::size_t f = 0; f < ex.size(); ++f) mean[f] += v[f] / seeds, var[f] += se[f] * se[f] / (seeds * seeds);
      }
      std::printf("[5] grazing observer at height %g: %s observer exact %.6g, estimate %.6g, z = %.2f; ancestor exact %.6g, "
                  "z = %.2f (%d x %d samples)\n",
                  height, m.c_str(), ex[1], mean[1], var[1] > 0 ? (mean[1] - ex[1]) / std::sqrt(var[1]) : 0.0, ex[2],
                  var[2] > 0 ? (mean[2] - ex[2]) / std::sqrt(var[2]) : 0.0, seeds, n);
    }
  }
}

// 6. The exact-speed issue's three Sponza query sets: exact (the query and the correct rounding
// of every factor, as `vkd factor` does) against mc at 512 samples, per query on one core, in the
// same run; the median and total ratios; F(B) alone (the same query without an observer) against
// mc likewise; then the exact set on 2 cores (queries in parallel).
// Each time is the best of kSetRounds rounds over the set (exact, float-split: one query each; mc:
// the mean of 10 estimates), taken alike for all three, so that the VM's bursts of noise (single
// runs moved a ratio by up to 1.5x) do not land on one side of a ratio.
constexpr int kSetRounds = 5;
// The exact factors (full, observer, ancestors) of one query, rounded to double, and its time.
// `views` false: the same query with no observer, so only the box's receivers (the scene's
// triangles clipped to B(x)) and the correct rounding of F(B): the part of every exact query that
// no visibility work can avoid (its time against mc's says how much of the exact/mc budget is
// left for visibility); `values` is then {F(B)}.
// `stats`: where to leave the query's work counts (ExactStats: receivers, passes).
double exact_time(const ExactReference& ref, const Case& c, const Query& q, std::vector<double>* values = nullptr,
                  bool views = true, ExactStats* stats = nullptr) {
  auto t0 = Clock::now();
  const ExactQueryResult r =
      views ? ref.query(c.kernel, q.x, c.observer, q.ancestors, {}) : ref.query(c.kernel, q.x, std::nullopt, {}, {});
  std::vector<double> v = rounded_factors(r);
  double sink = r.full.area.to_double();
  for (double f : v) sink += f;
  if (r.observer) sink += r.observer->area.to_double();
  for (const auto& d : r.ancestors) sink += d.area.to_double();
  const double t = since(t0);
  if (!(sink >= 0)) std::printf("    (negative factor?)\n");
  if (values) *values = std::move(v);
  if (stats) *stats = r.stats;
  return t;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void bench_query_set(const Case& c, const std::string& label, const fast::EmbreeScene& rays, const fast::TriangleBvh& bvh,
                     const ExactReference& ref) {
  auto mc = fast::make_estimator("mc");
  std::vector<double> ratio, full_ratio;
  std::size_t fs_fail = 0;
  double fs_err = 0;
  const fast::FastScene fscene{c.scene.triangles, rays, &bvh};
  tbb::task_arena one(1);
  // Rounds outside, queries inside: a burst of noise then hits one round of several queries, not
  // every round of one.
  const std::size_t nq = c.queries.size();
  std::vector<double> e(nq, HUGE_VAL), tf(nq, HUGE_VAL), m(nq, HUGE_VAL), ef(nq, HUGE_VAL);
  std::vector<std::vector<double>> ev(nq), evf(nq);  // the factors of the whole query, and F(B) alone
  std::vector<fast::FloatSplitEstimate> fs(nq);
  std::vector<ExactStats> st(nq);  // each query's work counts (the same in every round)
  const int reps = 10;
  for (int round = 0; round < kSetRounds; ++round)
    for (std::size_t qi = 0; qi < nq; ++qi) {
      const Query& q = c.queries[qi];
      one.execute([&] { e[qi] = std::min(e[qi], exact_time(ref, c, q, &ev[qi], true, &st[qi])); });
      one.execute([&] { ef[qi] = std::min(ef[qi], exact_time(ref, c, q, &evf[qi], false)); });
      // float-split on the same query (one core)
      const auto tf0 = Clock::now();
      one.execute([&] { fs[qi] = fast::float_split(fscene, c.kernel, q.x, c.observer, q.ancestors); });
      tf[qi] = std::min(tf[qi], since(tf0));
      auto t0 = Clock::now();
      for (int s = 0; s < reps; ++s)
        mc->estimate({c.scene.triangles, rays}, c.kernel, q.x, c.observer, q.ancestors, qi, {512, std::uint64_t(s)});
      m[qi] = std::min(m[qi], since(t0) / reps);
    }
  for (std::size_t qi = 0; qi < nq; ++qi) {
    // float-split's failures and error against exact (relative to the exact factor; an exact zero
    // against the full factor).
    const std::vector<double> fv = fast::factor_values(fs[qi].estimate);
    double err = fv.size() == ev[qi].size() ? 0 : HUGE_VAL;
    for (std::size_t i = 0; i < fv.size() && i < ev[qi].size(); ++i)
      err = std::max(err, std::fabs(fv[i] - ev[qi][i]) / (ev[qi][i] != 0 ? std::fabs(ev[qi][i]) : ev[qi][0]));
    fs_fail += fs[qi].failures.size();
    fs_err = std::max(fs_err, err);
    ratio.push_back(e[qi] / m[qi]);
    full_ratio.push_back(ef[qi] / m[qi]);
    if (evf[qi][0] != ev[qi][0])
      std::printf("    %s query %zu: F(B) without the observer differs from the whole query's (%.17g, %.17g)\n", label.c_str(),
                  qi, evf[qi][0], ev[qi][0]);
    std::printf("    %s query %zu: exact %.3g s, mc(512) %.3g s, exact/mc %.1f (F(B) alone %.3g s, /mc %.1f); float-split %.3g s "
                "(exact/float-split %.1f), %zu failures, error %.2g\n", label.c_str(), qi, e[qi], m[qi], e[qi] / m[qi], ef[qi],
                ef[qi] / m[qi], tf[qi], e[qi] / tf[qi], fs[qi].failures.size(), err);
  }
  double se = 0, sm = 0;
  for (std::size_t i = 0; i < nq; ++i) se += e[i], sm += m[i];
  // The same exact queries on 2 cores: queries in parallel (and receivers within each).
  double t2 = HUGE_VAL;
  {
    tbb::task_arena two(2);
    for (int round = 0; round < kSetRounds; ++round) {
      auto t0 = Clock::now();
      two.execute([&] {
        tbb::parallel_for(std::size_t(0), c.queries.size(), [&](std::size_t qi) { exact_time(ref, c, c.queries[qi]); },
                          tbb::simple_partitioner());
      });
      t2 = std::min(t2, since(t0));
    }
  }
  std::printf("[6] %s (%zu queries, h = %g; every time the best of %d): exact per query %.3g..%.3g s (median %.3g), mc(512) median %.3g s; "
              "exact/mc median %.1f, total %.1f; exact on 2 cores %.3g s against %.3g s on one (speed-up %.2f)\n",
              label.c_str(), c.queries.size(), c.kernel.h[0], kSetRounds, *std::min_element(e.begin(), e.end()),
              *std::max_element(e.begin(), e.end()), median(e), median(m), median(ratio), se / sm, t2, se, se / t2);
  const double sef = std::accumulate(ef.begin(), ef.end(), 0.0);
  std::printf("[6] %s F(B) alone (no observer: the receivers and the full factor, what every exact query does before any "
              "visibility): %.3g s in all, %.0f%% of exact's; F(B)/mc median %.1f, total %.1f\n",
              label.c_str(), sef, 100 * sef / se, median(full_ratio), sef / sm);
  const double sf = std::accumulate(tf.begin(), tf.end(), 0.0);
  std::printf("[6] %s float-split: %.3g s in all against exact's %.3g s (exact / float-split %.1f), median %.3g s; "
              "%zu failures; largest error against exact %.2g\n",
              label.c_str(), sf, se, se / sf, median(tf), fs_fail, fs_err);
  // mc at matched accuracy: the samples that mc needs for a relative standard deviation of 1e-3
  // on the observer factor (the sd of kSeeds estimates at 512 samples, relative to exact's
  // factor, scaled by 1 / sqrt(samples); from 40 estimates the sd itself is known to about +-11%,
  // the samples to about +-23%), and their time extrapolated linearly from mc's at 512
  // (\warning an extrapolation: on the centroid set, one run, mc's time per sample stayed within
  // ~15% of its value at 512 from 2^16 to 2^20 samples), against exact's.
  constexpr int kSeeds = 40;
  std::vector<double> need(nq), tneed(nq), ratio3(nq);
  for (std::size_t qi = 0; qi < nq; ++qi) {
    const Query& q = c.queries[qi];
    double s1 = 0, s2 = 0;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const std::vector<double> f = fast::factor_values(
          mc->estimate({c.scene.triangles, rays}, c.kernel, q.x, c.observer, q.ancestors, qi, {512, std::uint64_t(1000 + seed)}));
      const double o = f.size() > 1 ? f[1] : f[0];
      s1 += o, s2 += o * o;
    }
    const double mean = s1 / kSeeds, sd = std::sqrt(std::max(0.0, (s2 - kSeeds * mean * mean) / (kSeeds - 1)));
    const double ex = ev[qi].size() > 1 ? ev[qi][1] : ev[qi][0];
    const double rel = ex != 0 ? sd / std::fabs(ex) : HUGE_VAL;
    need[qi] = 512 * (rel / 1e-3) * (rel / 1e-3);
    tneed[qi] = m[qi] * need[qi] / 512;
    ratio3[qi] = e[qi] / tneed[qi];
  }
  std::printf("[6] %s at matched accuracy: mc needs %.3g..%.3g samples for a relative sd of 1e-3 on the observer factor "
              "(median %.3g; %d seeds at 512), %.3g..%.3g s extrapolated; exact / that mc median %.3g, largest %.3g\n",
              label.c_str(), *std::min_element(need.begin(), need.end()), *std::max_element(need.begin(), need.end()),
              median(need), kSeeds, *std::min_element(tneed.begin(), tneed.end()), *std::max_element(tneed.begin(), tneed.end()),
              median(ratio3), *std::max_element(ratio3.begin(), ratio3.end()));
  // What the median threshold (exact/mc <= 25) leaves per receiver and per pass, against
  // what exact and float-split (the same method in plain doubles, no exact arithmetic at all)
  // spend; the medians are over the queries (a query's receivers and passes from ExactStats).
  std::vector<double> fsm(nq), er(nq), ep(nq), fr(nq), br(nq), bp(nq);
  for (std::size_t i = 0; i < nq; ++i) {
    const double nrec = double(std::max<std::size_t>(1, st[i].receivers)), npass = double(std::max<std::size_t>(1, st[i].passes));
    fsm[i] = tf[i] / m[i];
    er[i] = 1e6 * e[i] / nrec;
    ep[i] = 1e6 * (e[i] - ef[i]) / npass;
    fr[i] = 1e6 * tf[i] / nrec;
    br[i] = 1e6 * 25 * m[i] / nrec;
    bp[i] = 1e6 * std::max(0.0, 25 * m[i] - ef[i]) / npass;
  }
  std::printf("[6] %s against the threshold: float-split/mc median %.1f, total %.1f; per receiver (median over the queries) "
              "exact %.1f us, float-split %.1f us, 25 x mc %.1f us; per pass, exact less F(B) %.1f us against what 25 x mc "
              "leaves after F(B), %.1f us\n",
              label.c_str(), median(fsm), sf / sm, median(er), median(fr), median(br), median(ep), median(bp));
}

// The set as a case file (so that `vkd factor` can run it), next to the benchmark's binary.
void write_case(const std::string& path, const Case& c, const std::string& scene_file) {
  nlohmann::json j;
  j["scene"] = {{"file", scene_file}};
  j["kernel"] = {{"h", c.kernel.h}};
  j["observer"] = *c.observer;
  j["queries"] = nlohmann::json::array();
  for (const Query& q : c.queries) j["queries"].push_back({{"x", q.x}, {"ancestors", q.ancestors}});
  std::ofstream(path) << j.dump(1) << "\n";
}

// tools/bench's Sponza centroid queries: centroids of three seeded random triangles, h = 2,
// observer (0, 60, 0), one ancestor.
Case sponza_centroids(const Scene& scene) {
  Case cen;
  cen.path = "sponza centroids";
  cen.scene = scene;
  cen.kernel.h = {2, 2, 2};
  cen.observer = Vec3{0, 60, 0};
  std::mt19937_64 g(3);
  for (int i = 0; i < 3; ++i) {
    const Triangle& tr = scene.triangles[g() % scene.triangles.size()];
    Query q;
    q.x = (1.0 / 3) * (tr[0] + tr[1] + tr[2]);
    q.ancestors = {Vec3{30, 80, 10}};
    cen.queries.push_back(q);
  }
  return cen;
}

// "Pixels": first hits of `count` seeded camera rays through the pixels of a width x height image
// from the floor case's observer in the atrium (looking at (0, 10, 0), y up, 60 degrees vertical
// field of view), h = 2, the floor set's two ancestors. Rays that hit nothing are drawn again.
Case sponza_pixels(const Case& floor, const fast::EmbreeScene& rays, std::size_t count, int width, int height,
                   std::uint64_t seed) {
  Case pix;
  pix.scene = floor.scene;
  pix.kernel.h = {2, 2, 2};
  pix.observer = floor.observer;
  const Vec3 o = *floor.observer, look{0, 10, 0}, up{0, 1, 0};
  auto unit = [](Vec3 v) { return (1.0 / std::sqrt(dot(v, v))) * v; };
  const Vec3 f = unit(look - o), r = unit(cross(f, up)), u = cross(r, f);
  const double t = std::tan(M_PI / 6), aspect = double(width) / height;
  std::mt19937_64 g(seed);
  while (pix.queries.size() < count) {
    const int px = int(g() % unsigned(width)), py = int(g() % unsigned(height));
    const double sx = (2.0 * (px + 0.5) / width - 1.0) * t * aspect, sy = (1.0 - 2.0 * (py + 0.5) / height) * t;
    const auto hit = rays.intersect(o, unit(f + sx * r + sy * u));
    if (hit.tri == fast::EmbreeScene::kNone) continue;
    Query q;
    q.x = hit.p;
    q.ancestors = floor.queries[0].ancestors;
    pix.queries.push_back(q);
  }
  return pix;
}

// `floor`: the shared floor case (../shared/perf/sponza_floor.json), its scene Sponza.
void bench_sponza_sets(const Case& floor, const std::string& shared) {
  const Scene& scene = floor.scene;
  fast::EmbreeScene rays(scene.triangles);
  const fast::TriangleBvh bvh(scene.triangles);  // float-split's, for the three sets (one scene)
  ExactReference ref(scene);
  bench_query_set(floor, "sponza floor", rays, bvh, ref);
  const Case pix = sponza_pixels(floor, rays, 6, 64, 48, 11);
  write_case("bench_sponza_pixels.json", pix, shared + "/scenes/sponza.obj");
  bench_query_set(pix, "sponza pixels", rays, bvh, ref);
  const Case cen = sponza_centroids(scene);
  write_case("bench_sponza_centroids.json", cen, shared + "/scenes/sponza.obj");
  bench_query_set(cen, "sponza centroids", rays, bvh, ref);
}

// [7] What hides the hidden receivers of the three Sponza sets from each viewpoint, estimated by
// rays (Embree, double: a measurement for the exact engine's design, no result of vkd's): a
// receiver (a triangle meeting the box) counts as hidden when all of its 48 sampled points in the
// box are; as hidden in front of the box when the segment from the viewpoint to the point where
// its ray enters the box is blocked for all of them too (occluders outside the box: a view of the
// box's front faces, shared by all receivers, would decide it); as back-facing when the viewpoint
// lies behind its plane (its vertex order's normal: mostly hidden by its own object's front).
void bench_hidden(const Case& c, const std::string& label, const fast::EmbreeScene& rays) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  std::size_t all = 0, hidden = 0, before = 0, back = 0;
  for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
    const Query& q = c.queries[qi];
    Vec3 lo, hi;
    for (int m = 0; m < 3; ++m) lo[m] = q.x[m] - c.kernel.h[m], hi[m] = q.x[m] + c.kernel.h[m];
    std::vector<Vec3> views{*c.observer};
    views.insert(views.end(), q.ancestors.begin(), q.ancestors.end());
    for (std::size_t vi = 0; vi < views.size(); ++vi) {
      const Vec3& v = views[vi];
      std::size_t n = 0, nh = 0, nb = 0, nback = 0;
      for (std::size_t t : rays.box_candidates(lo, hi)) {
        const Triangle& T = c.scene.triangles[t];
        int inside = 0, hid = 0, hid_before = 0;
        for (int s = 0; s < 400 && inside < 48; ++s) {
          double a = U(rng), b = U(rng);
          if (a + b > 1) a = 1 - a, b = 1 - b;
          const Vec3 p = T[0] + a * (T[1] - T[0]) + b * (T[2] - T[0]);
          bool in = true;
          for (int m = 0; m < 3; ++m) in = in && p[m] > lo[m] && p[m] < hi[m];
          if (!in) continue;
          ++inside;
          if (rays.visible(v, p, t)) continue;
          ++hid;
          double enter = 0;  // the ray's parameter where it enters the box (v outside it)
          for (int m = 0; m < 3; ++m)
            if (p[m] != v[m]) enter = std::max(enter, std::min((lo[m] - v[m]) / (p[m] - v[m]), (hi[m] - v[m]) / (p[m] - v[m])));
          if (!rays.visible(v, v + enter * (p - v), t)) ++hid_before;
        }
        if (inside == 0) continue;
        ++n;
        if (hid < inside) continue;
        ++nh;
        nb += hid_before == inside;
        nback += dot(cross(T[1] - T[0], T[2] - T[0]), v - T[0]) < 0;
      }
      std::printf("    %s query %zu, %s: %zu receivers, %zu hidden (%zu hidden in front of the box, %zu back-facing)\n",
                  label.c_str(), qi, vi == 0 ? "observer" : ("ancestor " + std::to_string(vi - 1)).c_str(), n, nh, nb, nback);
      all += n, hidden += nh, before += nb, back += nback;
    }
  }
  std::printf("[7] %s: %zu (receiver, viewpoint) pairs, %zu hidden: %.0f%% of those in front of the box, %.0f%% back-facing\n",
              label.c_str(), all, hidden, 100.0 * double(before) / double(std::max<std::size_t>(hidden, 1)),
              100.0 * double(back) / double(std::max<std::size_t>(hidden, 1)));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = argc > 1 ? argv[1] : ".", shared = argc > 2 ? argv[2] : src + "/../shared";
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // [6] runs outside the one-thread cap below (it measures one core and two cores itself).
  if (argc > 3 && std::string(argv[3]) == "sponza-sets") {  // tools/bench/run sponza-sets: [6] alone
    bench_sponza_sets(load_case(shared + "/perf/sponza_floor.json"), shared);
    return 0;
  }
  if (argc > 3 && std::string(argv[3]) == "sponza-hidden") {  // tools/bench/run sponza-hidden: [7] alone
    const Case floor = load_case(shared + "/perf/sponza_floor.json");
    fast::EmbreeScene rays(floor.scene.triangles);
    bench_hidden(floor, "sponza floor", rays);
    bench_hidden(sponza_pixels(floor, rays, 6, 64, 48, 11), "sponza pixels", rays);
    bench_hidden(sponza_centroids(floor.scene), "sponza centroids", rays);
    return 0;
  }
  if (argc > 3 && std::string(argv[3]) == "sponza-image") {
    // tools/bench/run sponza-image: writes bench_sponza_image256.json, 64 random pixels of a
    // 256 x 256 image (the pixel set's camera), to time a whole exact reference image by sampling
    // (README, "Sharding over Slurm").
    const Case floor = load_case(shared + "/perf/sponza_floor.json");
    fast::EmbreeScene rays(floor.scene.triangles);
    write_case("bench_sponza_image256.json", sponza_pixels(floor, rays, 64, 256, 256, 256),
               shared + "/scenes/sponza.obj");
    std::printf("wrote bench_sponza_image256.json: 64 random pixels of a 256 x 256 Sponza image\n");
    return 0;
  }
  auto one = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
  if (argc > 3 && std::string(argv[3]) == "closed-form") {  // tools/bench/run closed-form: [3] alone
    bench_closed_form();
    return 0;
  }
  Case def = load_case(src + "/cases/default/case.json");
  if (argc > 3 && std::string(argv[3]) == "rays") {  // tools/bench/run rays: [1] alone, default and Sponza
    bench_rays(def);
    bench_rays(sponza_centroids(load_case(shared + "/perf/sponza_floor.json").scene));
    return 0;
  }
  bench_rays(def);
  bench_cv(def);
  bench_closed_form();
  bench_grazing();
  bench_exact_vs_mc(def, "cases/default");
  // Sponza (loaded once): the rays of the centroid queries, then [6] (whose centroid set is the
  // one [4] used to time).
  try {
    const Case floor = load_case(shared + "/perf/sponza_floor.json");
    bench_rays(sponza_centroids(floor.scene));
    one.reset();
    bench_sponza_sets(floor, shared);
  } catch (const std::exception& e) {
    std::printf("[4] sponza: skipped (%s)\n", e.what());
  }
  return 0;
}
