#include "estimate/mc_normalizer.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "estimate/density_estimate.h"  // ExactNormalizer
#include "fast/counter_rng.h"
#include "vkd/error.h"

namespace vkd {

McNormalizer::McNormalizer(const ExactReference& ref, Normalization method, int samples, std::uint64_t seed,
                           const fast::EmbreeScene* rays, AncestorSamples ancestors)
    : ref_(ref), method_(method), ancestor_samples_(ancestors) {
  if (method == Normalization::Exact) throw std::invalid_argument("McNormalizer: exact is not a Monte Carlo normalization");
  if (samples < 1)
    throw InputError("Monte Carlo normalization needs at least 1 sample per factor (" + std::to_string(samples) + " asked)");
  if (rays && rays->size() != ref.scene().triangles.size())
    throw std::invalid_argument("McNormalizer: the shared Embree scene is not the reference's scene");
  est_ = fast::make_estimator(normalization_name(method));
  if (!rays) own_rays_ = std::make_unique<fast::EmbreeScene>(ref.scene().triangles);
  rays_ = rays ? rays : own_rays_.get();
  set_.samples = samples;
  set_.seed = seed;
}

McNormalizer::~McNormalizer() = default;

std::unique_ptr<Normalizer> make_normalizer(const ExactReference& ref, Normalization n, int samples,
                                            std::uint64_t seed, const fast::EmbreeScene* rays, AncestorSamples ancestors) {
  if (n == Normalization::Exact) return std::make_unique<ExactNormalizer>(ref);
  return std::make_unique<McNormalizer>(ref, n, samples, seed, rays, ancestors);
}

Factors McNormalizer::factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                              bool need_observer, const std::vector<Vec3>& ancestors,
                                 const std::vector<double>& weights) const {
  Factors f;
  f.tangent = ref_.tangent_factor(k, x, tri).to_double();
  if (!(need_observer && y)) return f;
  std::uint64_t key = fast::splitmix64(tri);
  for (int m = 0; m < 3; ++m) {
    std::uint64_t b;
    std::memcpy(&b, &x[m], 8);
    key = fast::splitmix64(key ^ b);
  }
  for (int m = 0; m < 3; ++m) {
    std::uint64_t b;
    std::memcpy(&b, &k.h[m], 8);
    key = fast::splitmix64(key ^ b);
  }
  fast::FastScene s{ref_.scene().triangles, *rays_};
  fast::EstimatorSettings set = set_;
  if (method_ == Normalization::McCv && ancestor_samples_ == AncestorSamples::Weighted &&
      weights.size() == ancestors.size())
    set.ancestor_weights = weights;
  fast::QueryEstimate e = est_->estimate(s, k, x, y, ancestors, key, set);
  f.observer = e.observer->value;
  f.observer_stderr = e.observer->stderr_;
  for (const auto& a : e.ancestors) {
    f.ancestors.push_back(a.value);
    f.ancestors_stderr.push_back(a.stderr_);
  }
  return f;
}

}  // namespace vkd
