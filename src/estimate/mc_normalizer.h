// mc_normalizer.h: normalization factors from the fast Monte Carlo estimators (mc, mc-cv on
// Embree, src/fast/) with their standard errors, for `vkd estimate --normalize mc|mc-cv` and
// `vkd render`. F_t (no visibility) is the exact tangent factor, so `none` and `VO` match the exact
// normalizer. The random streams of a point are keyed by a hash of the bits of x and its triangle
// (plus the seed), so results do not depend on the order or thread in which points are asked.
#pragma once
#include <memory>
#include <vector>

#include "estimate/normalizer.h"
#include "fast/estimator.h"
#include "vkd/exact_domains.h"

namespace vkd {

class McNormalizer : public Normalizer {
 public:
  /// `method`: Mc or McCv (std::invalid_argument for Exact); `samples` >= 1 per factor (InputError
  /// otherwise). `rays`: an Embree scene of ref's triangles to share (a renderer's); null: the
  /// normalizer builds its own.
  McNormalizer(const ExactReference& ref, Normalization method, int samples, std::uint64_t seed,
               const fast::EmbreeScene* rays = nullptr, AncestorSamples ancestors = AncestorSamples::Weighted);
  ~McNormalizer() override;
  Factors factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                  bool need_observer, const std::vector<Vec3>& ancestors,
                  const std::vector<double>& weights = {}) const override;
  const char* name() const override { return normalization_name(method_); }

 private:
  const ExactReference& ref_;
  Normalization method_;
  std::unique_ptr<fast::Estimator> est_;
  std::unique_ptr<fast::EmbreeScene> own_rays_;  ///< when no scene is shared
  const fast::EmbreeScene* rays_ = nullptr;
  fast::EstimatorSettings set_;
  AncestorSamples ancestor_samples_ = AncestorSamples::Weighted;
};

/// The normalizer `n`: Exact (ExactNormalizer, the reference) or a Monte Carlo one (Mc, McCv:
/// McNormalizer with `samples` per factor, `seed`, and the Embree scene `rays` when one is shared).
/// The one place where vkd estimate and vkd render choose their factors.
std::unique_ptr<Normalizer> make_normalizer(const ExactReference& ref, Normalization n, int samples,
                                            std::uint64_t seed, const fast::EmbreeScene* rays = nullptr,
                                            AncestorSamples ancestors = AncestorSamples::Weighted);

}  // namespace vkd
