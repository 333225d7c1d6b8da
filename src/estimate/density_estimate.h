// density_estimate.h: the paper's density estimate (Eq. 7) at a surface point, stage by stage.
//
// Irradiance at x (watts per unit area) from the photons i with p_i in B(x), K_i = K(H^-1(p_i-x)):
//   none      sum K_i P_i / F_t                       (F_t: tangent plane of x's triangle in B(x))
//   VO        same over photons visible from y        / F_t
//   VONO      same                                    / F(D(y, x))
//   VONOVA    photons visible from y whose ancestor sees x,  / F(D(y, x))
//   VONOVANA  same photons, each / F(V(y, x, a_i))    (one factor per distinct ancestor)
// Visibility is exact and point-to-point (ExactReference::visible); the segment (y, p_i) does not
// see the photon's own triangle, the segment (a_i, x) does not see x's triangle. A photon whose
// factor is zero contributes zero. This one estimator serves `vkd estimate` and `vkd render`.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "estimate/normalizer.h"
#include "vkd/exact_domains.h"
#include "vkd/photon_map.h"
#include "vkd/error.h"

namespace vkd {

enum class Stage { None = 0, VO, VONO, VONOVA, VONOVANA };
constexpr std::array<const char*, 5> kStageNames = {"none", "VO", "VONO", "VONOVA", "VONOVANA"};
/// Parses "none,VO,..." (throws InputError on an unknown name).
std::vector<Stage> parse_stages(const std::string& list);
/// What a stage needs: the observer y (every stage but none), the observer factor F(D(y, x)) (VONO
/// and after), the ancestor-side visibility (VONOVA, VONOVANA), a factor per ancestor (VONOVANA).
constexpr bool needs_observer(Stage s) { return s != Stage::None; }
constexpr bool needs_observer_factor(Stage s) { return s == Stage::VONO || s == Stage::VONOVA || s == Stage::VONOVANA; }
constexpr bool needs_ancestor_visibility(Stage s) { return s == Stage::VONOVA || s == Stage::VONOVANA; }
constexpr bool needs_ancestor_factors(Stage s) { return s == Stage::VONOVANA; }

struct StageEstimate {
  double E = 0;         ///< irradiance estimate, W per unit area
  double E_stderr = 0;  ///< propagated from the factors' standard errors (0 for exact factors)
  std::size_t photons_used = 0;
  double factor = 0;    ///< the factor that divides the sum (F_t or F(D)); unused for VONOVANA
  std::size_t distinct_ancestors = 0;  ///< VONOVANA: factors computed, one per distinct ancestor
};

struct PointEstimate {
  std::size_t triangle = 0;  ///< the scene triangle x lies on (the lowest index if several)
  double F_t = 0, F_observer = 0;
  std::vector<std::optional<StageEstimate>> stages;  ///< indexed by Stage; empty where not asked
  double time_s = 0;
  bool has(Stage s) const { return std::size_t(s) < stages.size() && stages[std::size_t(s)]; }
  /// The estimate of a stage that was asked (std::bad_optional_access otherwise).
  const StageEstimate& at(Stage s) const { return stages.at(std::size_t(s)).value(); }
};

/// How the ancestor-side validation (VONOVA, VONOVANA) treats an ancestor a lying exactly in the
/// plane of x's triangle. The point-to-point contract alone says a sees x (coplanar triangles do
/// not block); but a sees x's surface edge-on, the contract's zero-area case, and no light leaves
/// a towards x (cos = 0 at x): its photons land only on the other surfaces in B(x). Counting them
/// biases VONOVANA upwards at every concave corner, because F(V(y, x, a)) then holds only those
/// other surfaces (measured on cases/half: +40% at the foot of a side wall). "In the plane": the
/// ancestor point exactly, or its triangle (Photon::ancestor_tri, when known) exactly coplanar.
enum class CoplanarAncestors {
  See,    ///< the point-to-point contract alone (`vkd factor`'s ancestor_visible)
  Blind,  ///< an ancestor in x's plane does not see x
};

/// The names, as vkd's outputs write them ("coplanar_ancestors" in JSON).
constexpr std::array<std::pair<const char*, CoplanarAncestors>, 2> kCoplanarAncestorsNames = {
    {{"see", CoplanarAncestors::See}, {"blind", CoplanarAncestors::Blind}}};
const char* coplanar_ancestors_name(CoplanarAncestors c);

class DensityEstimator {
 public:
  /// `ref` decides visibility and finds x's triangle; `norm` gives the factors; `y` the observer
  /// (needed for every stage but none).
  DensityEstimator(const ExactReference& ref, const Normalizer& norm, const KernelBox& k,
                   const std::optional<Vec3>& y, const PhotonMap& photons,
                   CoplanarAncestors coplanar = CoplanarAncestors::See);
  /// Throws InputError when x lies on no scene triangle, or a stage needs an absent observer.
  PointEstimate estimate(const Vec3& x, const std::vector<Stage>& stages) const;
  /// The same with x's triangle given (a renderer's hit triangle): x need not lie on it exactly
  /// (a hit point rounded off a tilted plane); x is used as given everywhere else.
  PointEstimate estimate(const Vec3& x, std::size_t tri, const std::vector<Stage>& stages) const;

 private:
  const ExactReference& ref_;
  const Normalizer& norm_;
  KernelBox k_;
  std::optional<Vec3> y_;
  const PhotonMap& map_;
  CoplanarAncestors coplanar_;
  /// The ancestor of p lies in the plane of triangle tri: exactly, or on a triangle coplanar with it.
  bool ancestor_in_plane(const Photon& p, std::size_t tri) const;
};

/// Normalization by the exact reference (factors correctly rounded to double; zero stderr).
class ExactNormalizer : public Normalizer {
 public:
  explicit ExactNormalizer(const ExactReference& ref) : ref_(ref) {}
  Factors factors(const KernelBox& k, const Vec3& x, std::size_t tri, const std::optional<Vec3>& y,
                  bool need_observer, const std::vector<Vec3>& ancestors,
                  const std::vector<double>& weights = {}) const override;
  const char* name() const override { return "exact"; }

 private:
  const ExactReference& ref_;
};

}  // namespace vkd
