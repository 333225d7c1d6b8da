// sample_table.h: evaluating the integrand at many points in parallel, in a fixed layout, and the
// fixed-order statistics over it (what makes estimates independent of the thread count).
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "fast/surface_sampler.h"
#include "fast/visibility_integrand.h"

namespace vkd::fast {

/// rows x width values: row r holds the integrand at the point point_of(r).
struct SampleTable {
  std::size_t rows = 0, width = 0;
  std::vector<double> v;  // row-major
  double at(std::size_t r, std::size_t c) const { return v[r * width + c]; }
};

/// Evaluates `f` at point_of(r) for r in [0, rows), in parallel (TBB); each row is written by
/// exactly one task, so the table does not depend on the scheduling.
SampleTable evaluate_rows(const VisibilityIntegrand& f, const SurfaceSampler& s, std::size_t rows,
                          const std::function<void(std::size_t, double&, double&)>& unit_point_of);

/// evaluate_rows on n independent uniform points: row i from the counter streams (seed, q, 0, i)
/// and (seed, q, 1, i). The samples of mc and of mc-cv's occluded part.
SampleTable evaluate_uniform(const VisibilityIntegrand& f, const SurfaceSampler& s, std::size_t n, std::uint64_t seed,
                             std::uint64_t q);

/// Mean and standard error of the mean (sample standard deviation / sqrt(n)) of values g(r) for
/// r in [begin, end), two-pass, in index order.
struct MeanSe {
  double mean = 0, se = 0;
};
MeanSe mean_se(std::size_t begin, std::size_t end, const std::function<double(std::size_t)>& g);

/// mean_se of every column of `t` over all its rows: entry c equals, bit for bit,
/// mean_se(0, t.rows, [&](std::size_t r) { return t.at(r, c); }) (the same sums in the same
/// order), in two passes over the table and without a call per value.
std::vector<MeanSe> column_mean_se(const SampleTable& t);

}  // namespace vkd::fast
