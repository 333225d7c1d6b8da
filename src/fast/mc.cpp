// mc: the paper's Eq. 9. N independent uniform samples on the clipped surfaces in B(x) (pdf 1/A),
// F_f ~ (A / N) sum_i K(p_i) V_f(p_i); stderr = A s_f / sqrt(N) with s_f the sample standard
// deviation of K V_f. The full factor is estimated the same way (V = 1).
#include <chrono>

#include "fast/estimator.h"
#include "fast/sample_table.h"

namespace vkd::fast {

namespace {

class Mc : public Estimator {
 public:
  std::string name() const override { return "mc"; }
  std::string sampler() const override { return "independent uniform (splitmix64 counter streams)"; }
  QueryEstimate estimate(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                         const std::vector<Vec3>& ancestors, std::uint64_t q, const EstimatorSettings& set) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ClippedPiece> pieces = box_polygons(s, k, x);
    const SurfaceSampler sampler(pieces);
    const VisibilityIntegrand f(s.rays, s.triangles, pieces, k, x, y, ancestors);
    const std::size_t n = std::size_t(set.samples), M = f.factors();
    const SampleTable tab = evaluate_uniform(f, sampler, n, set.seed, q);
    const double A = sampler.area();
    QueryEstimate e = new_estimate(pieces, n);
    const std::vector<MeanSe> st = column_mean_se(tab);  // = scaled_mean's, column by column
    auto value = [&](std::size_t col) { return Value{A * st[col].mean, A > 0 ? A * st[col].se : 0.0}; };
    auto area = [&](std::size_t col) { return value(col).value; };
    e.full = value(0);
    finish_estimate(e, M, value, area, t0);
    return e;
  }
};

}  // namespace

std::unique_ptr<Estimator> make_mc() { return std::make_unique<Mc>(); }

}  // namespace vkd::fast
