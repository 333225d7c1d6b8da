// mc_normalizer.h: normalization factors from the fast Monte Carlo estimators (mc, mc-cv on
// Embree, src/fast/) with their standard errors, for `vkd estimate --normalize mc|mc-cv` and
// `vkd render`. F_t (no visibility) is the exact tangent factor, so `none` and `VO` match the exact
// normalizer. The random streams of a point are keyed by a hash of the bits of x and its triangle
// (plus the seed), so results do not depend on the order or thread in which points are asked.
#pragma once
#include <memory>

#include "estimate/normalizer.h"
#include "fast/estimator.h"
#include "vkd/exact_domains.h"

namespace vkd {

class McNormalizer : public Normalizer {
 public:
  /// `method`: a name of fast::make_estimator (throws InputError otherwise).
  McNormalizer(const ExactReference& ref, const std::string& method, int samples, std::uint64_t seed);
  ~McNormalizer() override;
  Factors factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                  bool need_observer, const std::vector<Vec3>& ancestors) const override;
  const char* name() const override { return name_.c_str(); }

 private:
  const ExactReference& ref_;
  std::string name_;
  std::unique_ptr<fast::Estimator> est_;
  std::unique_ptr<fast::EmbreeScene> rays_;
  fast::EstimatorSettings set_;
};

/// The normalizer named `name`: "exact" (ExactNormalizer, the reference) or a Monte Carlo one
/// ("mc", "mc-cv": McNormalizer with `samples` per factor and `seed`); InputError otherwise. The
/// one place where vkd estimate and vkd render choose their factors.
std::unique_ptr<Normalizer> make_normalizer(const ExactReference& ref, const std::string& name, int samples,
                                            std::uint64_t seed);

}  // namespace vkd
