// mc-stratified: randomized quasi-Monte Carlo. The N samples are R = min(16, N) independent
// replicates of an n = floor(N / R) point Hammersley set (i / n, radical inverse base 2 of i),
// each under its own uniform Cranley-Patterson rotation (a random shift modulo 1), fed through
// the same measure-preserving map onto the clipped surfaces as mc. Every point is uniform, so each
// replicate mean is unbiased; the replicates are independent, so the estimate is their mean and
// stderr = (standard deviation of the R replicate means) / sqrt(R): an honest error bar with R-1
// degrees of freedom, whatever the smoothness of the integrand.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "fast/estimator.h"
#include "fast/rqmc.h"
#include "fast/sample_table.h"

namespace vkd::fast {

namespace {

class McStratified : public Estimator {
 public:
  static constexpr std::size_t kReplicates = 16;
  std::string name() const override { return "mc-stratified"; }
  std::string sampler() const override {
    return "randomized QMC: Hammersley point set, Cranley-Patterson rotation, 16 independent replicates";
  }
  QueryEstimate estimate(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                         const std::vector<Vec3>& ancestors, std::uint64_t q, const EstimatorSettings& set) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ClippedPiece> pieces = box_polygons(s, k, x);
    const SurfaceSampler sampler(pieces);
    const VisibilityIntegrand f(s.rays, s.triangles, pieces, k, x, y, ancestors);
    const std::size_t R = std::min<std::size_t>(kReplicates, std::size_t(set.samples));
    const std::size_t n = std::size_t(set.samples) / R, M = f.factors();
    const SampleTable tab = evaluate_rows(f, sampler, R * n, [&](std::size_t row, double& u1, double& u2) {
      rotated_hammersley(n, row / n, row % n, set.seed, q, u1, u2);
    });
    const double A = sampler.area();
    QueryEstimate e = new_estimate(pieces, R * n);
    auto replicate_mean = [&](std::size_t r, std::size_t col) {
      double sum = 0;
      for (std::size_t i = 0; i < n; ++i) sum += tab.at(r * n + i, col);
      return sum / double(n);
    };
    auto value = [&](std::size_t col) { return scaled_mean(A, R, [&](std::size_t r) { return replicate_mean(r, col); }); };
    auto area = [&](std::size_t col) { return value(col).value; };
    e.full = value(0);
    finish_estimate(e, M, value, area, t0);
    return e;
  }
};

}  // namespace

std::unique_ptr<Estimator> make_mc_stratified() { return std::make_unique<McStratified>(); }

}  // namespace vkd::fast
