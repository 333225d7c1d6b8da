#include "estimate/mc_normalizer.h"

#include <cstring>

#include "estimate/density_estimate.h"  // ExactNormalizer
#include "fast/counter_rng.h"
#include "vkd/error.h"

namespace vkd {

McNormalizer::McNormalizer(const ExactReference& ref, const std::string& method, int samples, std::uint64_t seed)
    : ref_(ref), name_(method), est_(fast::make_estimator(method)) {
  if (!est_ || method == "mc-stratified") throw InputError("unknown normalization '" + method + "' (exact, mc, mc-cv)");
  if (samples < 1) throw InputError("--samples must be >= 1");
  rays_ = std::make_unique<fast::EmbreeScene>(ref.scene().triangles);
  set_.samples = samples;
  set_.seed = seed;
}

McNormalizer::~McNormalizer() = default;

std::unique_ptr<Normalizer> make_normalizer(const ExactReference& ref, const std::string& name, int samples,
                                            std::uint64_t seed) {
  if (name == "exact") return std::make_unique<ExactNormalizer>(ref);
  return std::make_unique<McNormalizer>(ref, name, samples, seed);  // throws for an unknown name
}

Factors McNormalizer::factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                              bool need_observer, const std::vector<Vec3>& ancestors) const {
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
  fast::QueryEstimate e = est_->estimate(s, k, x, y, ancestors, key, set_);
  f.observer = e.observer->value;
  f.observer_stderr = e.observer->stderr_;
  for (const auto& a : e.ancestors) {
    f.ancestors.push_back(a.value);
    f.ancestors_stderr.push_back(a.stderr_);
  }
  return f;
}

}  // namespace vkd
