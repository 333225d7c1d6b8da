// normalizer.h: where density estimation gets its normalization factors from.
#pragma once
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/kernel.h"

namespace vkd {

/// Where the factors come from: the exact reference (ExactNormalizer) or a Monte Carlo estimator
/// of src/fast/ (McNormalizer: mc, or mc-cv with the exact tangent factor as control variate).
enum class Normalization { Exact, Mc, McCv };
/// The names, as vkd's outputs write them ("normalize" in JSON).
constexpr std::array<std::pair<const char*, Normalization>, 3> kNormalizationNames = {
    {{"exact", Normalization::Exact}, {"mc", Normalization::Mc}, {"mc-cv", Normalization::McCv}}};
constexpr const char* normalization_name(Normalization n) {
  for (const auto& [name, v] : kNormalizationNames)
    if (v == n) return name;
  return "?";
}

/// How mc-cv spends samples on ancestor factors: by their weights in the estimate (a pilot, then
/// a budget of 2N where it reduces the variance most: EstimatorSettings::ancestor_weights, the
/// default) or N each, with each ancestor's own shadows (the `vkd factor` estimator as is).
enum class AncestorSamples { Weighted, Full };
constexpr std::array<std::pair<const char*, AncestorSamples>, 2> kAncestorSamplesNames = {
    {{"weighted", AncestorSamples::Weighted}, {"full", AncestorSamples::Full}}};

/// Factors for one estimation point x (box B(x) of half-widths h), with standard errors (zero for
/// exact normalizers). Units: area (scene units squared).
struct Factors {
  double tangent = 0, tangent_stderr = 0;    ///< F_t: the plane of x's triangle clipped to B(x)
  double observer = 0, observer_stderr = 0;  ///< F(D(y, x))
  std::vector<double> ancestors, ancestors_stderr;  ///< F(V(y, x, a_j)), one per requested ancestor
};

/// A source of normalization factors: the exact reference, or a Monte Carlo estimator.
class Normalizer {
 public:
  virtual ~Normalizer() = default;
  /// The factors at x on scene triangle `tri` seen from y; `need_observer` false skips D(y, x).
  /// `weights` (empty, or one per ancestor): what each ancestor's factor weighs in the estimate
  /// (its photons' kernel-weighted power), for a normalizer that spends its work by weight.
  virtual Factors factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                          bool need_observer, const std::vector<Vec3>& ancestors,
                          const std::vector<double>& weights = {}) const = 0;
  virtual const char* name() const = 0;
};

}  // namespace vkd
