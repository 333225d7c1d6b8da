#include "fast/sample_table.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "fast/counter_rng.h"

namespace vkd::fast {

namespace {

// evaluate_rows for any callable `unit_point_of` (a lambda: no std::function call per sample).
template <class PointOf>
SampleTable evaluate_rows_with(const VisibilityIntegrand& f, const SurfaceSampler& s, std::size_t rows,
                               const PointOf& unit_point_of) {
  SampleTable t;
  t.rows = rows;
  t.width = f.width();
  t.v.assign(rows * t.width, 0.0);
  if (s.area() <= 0) return t;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 32), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      double u1, u2;
      unit_point_of(i, u1, u2);
      f.eval(s.map(u1, u2), &t.v[i * t.width]);
    }
  });
  return t;
}

}  // namespace

SampleTable evaluate_rows(const VisibilityIntegrand& f, const SurfaceSampler& s, std::size_t rows,
                          const std::function<void(std::size_t, double&, double&)>& unit_point_of) {
  return evaluate_rows_with(f, s, rows, unit_point_of);
}

SampleTable evaluate_uniform(const VisibilityIntegrand& f, const SurfaceSampler& s, std::size_t n, std::uint64_t seed,
                             std::uint64_t q) {
  return evaluate_rows_with(f, s, n, [&](std::size_t i, double& u1, double& u2) {
    u1 = uniform01(seed, q, 0, i);
    u2 = uniform01(seed, q, 1, i);
  });
}

MeanSe mean_se(std::size_t begin, std::size_t end, const std::function<double(std::size_t)>& g) {
  MeanSe m;
  const std::size_t n = end - begin;
  if (n == 0) return m;
  double s = 0;
  for (std::size_t i = begin; i < end; ++i) s += g(i);
  m.mean = s / double(n);
  if (n < 2) {  // one value says nothing about its spread
    m.se = HUGE_VAL;
    return m;
  }
  double ss = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double d = g(i) - m.mean;
    ss += d * d;
  }
  m.se = std::sqrt(ss / double(n - 1) / double(n));
  return m;
}

std::vector<MeanSe> column_mean_se(const SampleTable& t) {
  const std::size_t n = t.rows, w = t.width;
  std::vector<MeanSe> m(w);
  if (n == 0) return m;
  std::vector<double> s(w, 0.0), ss(w, 0.0);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < w; ++c) s[c] += t.v[r * w + c];
  for (std::size_t c = 0; c < w; ++c) m[c].mean = s[c] / double(n);
  if (n < 2) {  // one value says nothing about its spread
    for (auto& x : m) x.se = HUGE_VAL;
    return m;
  }
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < w; ++c) {
      const double d = t.v[r * w + c] - m[c].mean;
      ss[c] += d * d;
    }
  for (std::size_t c = 0; c < w; ++c) m[c].se = std::sqrt(ss[c] / double(n - 1) / double(n));
  return m;
}

}  // namespace vkd::fast
