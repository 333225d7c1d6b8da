// exact_domains.h: exact kernel domains and normalization factors (the reference). No CGAL type
// appears in this header: CGAL stays inside the engine's files (exact_engine.h lists them).
#pragma once
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkd/case.h"
#include "vkd/domain.h"
#include "vkd/exact_number.h"
#include "vkd/kernel.h"
#include "vkd/scene.h"

namespace vkd {

struct ExactOptions {
  bool keep_pieces = false;    ///< keep the polygons (for VTK output and sample-based checks)
  bool ancestors = true;       ///< compute V(y, x, a_j); false: observer side only (reported skipped)
  bool hidden = false;         ///< also compute the hidden domain: full minus D(y, x), exactly
  /// false: no floating-point filter of vkd's own decides anything (no interval prefilters, no
  /// certified pruning of the candidate traversal, kernel integrals evaluated exactly rather than
  /// as enclosures); CGAL's predicates keep their own filters. The same results, slower: the
  /// tests compare the two paths.
  bool filters = true;
};

struct PhotonVisibility {
  bool observer_visible = false;  ///< p visible from y
  bool ancestor_visible = false;  ///< x visible from the photon's ancestor
};

/// What one query cost the engine (vkd factor --stats): where the time of an exact query goes.
struct ExactStats {
  std::size_t receivers = 0;     ///< scene triangles whose part in B(x) has area
  /// (receiver, viewpoint) shadow computations: each traversal of the tree, and each exact check
  /// of a few candidates (those the double guide proposes, cover_guess.h, or those that hid the
  /// previous receiver of a block), by the cover check (cover_check.h) or by their shadows'
  /// arrangement when it gives up
  std::size_t passes = 0;
  std::size_t candidates = 0;    ///< occluder candidates of those passes
  std::size_t shadows = 0;       ///< shadows kept (meeting the receiver's cover, not hiding it whole)
  std::size_t arrangements = 0;  ///< receivers split by an arrangement of shadow edges
  std::size_t curves = 0;        ///< segments inserted into those arrangements
  std::size_t edges = 0;         ///< edges of those arrangements after insertion
};

struct ExactQueryResult {
  Domain full;                      ///< all scene surfaces clipped to B(x)
  std::optional<Domain> observer;   ///< D(y, x), when there is an observer
  std::vector<Domain> ancestors;    ///< V(y, x, a_j), in case order
  std::optional<Domain> hidden;     ///< full minus D(y, x), when ExactOptions::hidden and there is an observer
  std::vector<PhotonVisibility> photons;
  std::vector<std::string> skipped; ///< stages that were provably unnecessary or not asked for
  ExactStats stats;                 ///< counts of the work done
  double time_s = 0;
};

/// The factors of a query rounded to double (SqrtSum::to_double), in output order: full, then
/// (with an observer) the observer and the ancestors.
std::vector<double> rounded_factors(const ExactQueryResult& r);

/// The exact reference over one scene: an AABB tree over its triangles is built once.
class ExactReference {
 public:
  explicit ExactReference(const Scene& scene);
  ~ExactReference();
  ExactReference(const ExactReference&) = delete;
  ExactReference& operator=(const ExactReference&) = delete;

  /// Factors of one query: box B(x) of half-widths k.h, observer y (optional), ancestors a_j.
  ExactQueryResult query(const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                         const std::vector<Vec3>& ancestors, const std::vector<PhotonProbe>& photons,
                         const ExactOptions& opt = {}) const;

  /// Exact point-to-point visibility: true when the open segment (v, p) crosses no scene
  /// triangle except coplanar ones and those whose plane contains v or p, and except the
  /// triangles listed in `exclude` (e.g. the triangles the endpoints lie on, by index) and the
  /// triangles coplanar with an excluded one (its coplanar neighbours, duplicates included).
  bool visible(const Vec3& v, const Vec3& p, const std::vector<std::size_t>& exclude = {}) const;

  /// The factor of the tangent plane of triangle t at x: the whole plane of t clipped to B(x),
  /// no visibility. Zero for a degenerate triangle.
  SqrtSum tangent_factor(const KernelBox& k, const Vec3& x, std::size_t t) const;

  /// True when p lies exactly in the plane of triangle t (an exact orientation predicate; false
  /// for a degenerate triangle). A viewpoint in the plane of x's triangle sees that surface
  /// edge-on: it sends no light to x (cos = 0 at x).
  bool in_plane_of(std::size_t t, const Vec3& p) const;
  /// True when the vertices of triangle s lie exactly in the plane of triangle t (both non-degenerate).
  bool coplanar(std::size_t s, std::size_t t) const;

  /// Indices of the triangles that contain x exactly (closed triangles), in scene order.
  std::vector<std::size_t> triangles_containing(const Vec3& x) const;

  const Scene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkd
