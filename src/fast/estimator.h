// estimator.h: fast estimators of the normalization factors (full, observer, ancestors), each with
// its own estimate of its standard error. One estimator per file: mc.cpp, mc_stratified.cpp,
// mc_cv.cpp. Deterministic: results depend only on (seed, query index, sample index), never on
// the number of threads (counter-based random numbers, reductions in a fixed order).
#pragma once
#include "fast/factor_method.h"
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fast/embree_scene.h"
#include "vkd/closed_form.h"
#include "vkd/kernel.h"
#include "vkd/scene.h"

namespace vkd::fast {

/// Settings of a run: N samples per query (the paper uses 512) and the seed.
struct EstimatorSettings {
  EstimatorSettings(int samples_ = 512, std::uint64_t seed_ = 0) : samples(samples_), seed(seed_) {}
  int samples = 512;
  std::uint64_t seed = 0;
  /// What each ancestor factor weighs in the estimate (one per ancestor: its photons' K P), or
  /// empty. Given, mc-cv spends its ancestor samples by them (the normalization of a render's
  /// VONOVANA, where every photon brings its own ancestor): `ancestor_pilot` samples each, then
  /// `ancestor_budget` more (negative: 2 `samples`) shared where they reduce the estimate's
  /// variance most (mc_cv.cpp); every ancestor is then sampled on what the observer sees.
  std::vector<double> ancestor_weights;
  int ancestor_pilot = 128;
  int ancestor_budget = -1;
};

/// One factor with its claimed standard error (same units: area).
struct Value {
  double value = 0, stderr_ = 0;
};

/// The estimate of one query, in the shape of the exact output (observer and ancestors only when
/// there is an observer). Areas: `area_full` is the closed-form clipped area; the observer and
/// ancestor areas are estimated with the same samples (no stderr claimed for areas).
struct QueryEstimate {
  Value full;
  std::optional<Value> observer;
  std::vector<Value> ancestors;
  double area_full = 0;
  std::optional<double> area_observer;
  std::vector<double> area_ancestors;
  long samples = 0;  ///< samples actually drawn (rays: at most samples x (1 + ancestors))
  double time_s = 0;
};

/// The factors of an estimate in the exact output's order: full, then (with an observer) the
/// observer and the ancestors.
std::vector<double> factor_values(const QueryEstimate& e);

/// The scene a run works on: its triangles and their Embree BVH (built once).
class TriangleBvh;
struct FastScene {
  const std::vector<Triangle>& triangles;
  const EmbreeScene& rays;
  /// A double-precision BVH for polytope queries (float-split's shadow volumes); float-split
  /// builds its own when it is not given (the sampling estimators never use it).
  const TriangleBvh* bvh = nullptr;
};

/// The scene's triangles clipped to B(x) (closed form per piece), candidates from the BVH.
/// `integrate` false: polygons and areas only (factor left 0).
std::vector<ClippedPiece> box_pieces(const FastScene& s, const KernelBox& k, const Vec3& x, bool integrate = true);

/// The polygons of box_pieces(s, k, x, false) for samplers, clipped in plain double instead of
/// double-double: the candidates' triangles in local coordinates p - x (rounded once), clipped
/// by the box's six planes in 3-D (Sutherland-Hodgman on fixed-size rings: no allocation per
/// clip) and kept when their area is positive. The rings have the double-double path's vertex
/// order (ccw in the plane frame, from the triangle's first vertex, the frame's half-planes in
/// their order), so a sampler's fans are the same and its points move by rounding only (except
/// where rounding decides whether a vertex lies on a box plane). Each piece has `triangle`,
/// `ring3` and `area` (|sum of the fan's cross products| / 2); `frame` and `ring` are empty and
/// `factor` 0 (no closed form). What mc samples on.
std::vector<ClippedPiece> box_polygons(const FastScene& s, const KernelBox& k, const Vec3& x);

/// Fills the observer and ancestor entries of `e` from per-column values: column 1 is the
/// observer, columns 2..M-1 the ancestors, and the areas are in columns M+1..2M-1 (the layout of
/// VisibilityIntegrand); M <= 1 means no observer.
void fill_visible_factors(QueryEstimate& e, std::size_t M, const std::function<Value(std::size_t)>& value,
                          const std::function<double(std::size_t)>& area);

/// The start of every Monte Carlo estimate: `samples` and the closed-form area of the pieces.
QueryEstimate new_estimate(const std::vector<ClippedPiece>& pieces, std::size_t samples);

/// The end of every Monte Carlo estimate: fill_visible_factors, then the time since t0.
void finish_estimate(QueryEstimate& e, std::size_t M, const std::function<Value(std::size_t)>& value,
                     const std::function<double(std::size_t)>& area, std::chrono::steady_clock::time_point t0);

/// A times the mean of g(0..n-1), with A times its standard error (0 when A is 0): a factor or an
/// area from n per-sample (or per-replicate) values over a sampled area A.
Value scaled_mean(double A, std::size_t n, const std::function<double(std::size_t)>& g);

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// The method name of `vkd factor --method`.
  virtual std::string name() const = 0;
  /// The sampler, for the output (e.g. the point set of a QMC estimator).
  virtual std::string sampler() const = 0;
  /// Estimates the factors of one query: box B(x) of half-widths k.h, observer y (optional),
  /// ancestors a_j (scene units). `query_index` keys the random streams.
  virtual QueryEstimate estimate(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                                 const std::vector<Vec3>& ancestors, std::uint64_t query_index,
                                 const EstimatorSettings& set) const = 0;
};

/// The estimator of a stochastic method (is_stochastic(m)); nullptr for another method.
std::unique_ptr<Estimator> make_estimator(FactorMethod m);
/// The same by name ("mc", "mc-stratified" or "mc-cv", kFactorMethodNames); nullptr for another name.
std::unique_ptr<Estimator> make_estimator(const std::string& name);
/// The names of the stochastic methods, in table order.
std::vector<std::string> estimator_names();

}  // namespace vkd::fast
