// exact_engine.h: the exact reference's engine, ExactReference::Impl: the scene as CGAL sees it
// and the steps of a query, each step in a translation unit of its own:
//   exact_receivers.cpp   the receivers (the scene's triangles clipped to B(x), in their plane
//                         frames, set up for the passes) and the integration of their pieces;
//   receiver_shadows.cpp  a pass: what one viewpoint casts on one receiver (candidates, filters,
//                         the guide and its exact check, the projected shadows);
//   receiver_split.cpp    the visible and hidden parts of one receiver: the arrangement of its
//                         shadows, faces labelled by winding numbers;
//   exact_domains.cpp     the query (receivers, passes in blocks, gathering) and the public
//                         interface (exact_domains.h).
// Internal to the exact reference (CGAL types throughout): included by those files only.
#pragma once
#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "vkd/candidate_traversal.h"  // the AABB tree and its polytope traversal
#include "vkd/cgal_kernel.h"
#include "vkd/cover_guess.h"          // GuideReceiver: the double guide of a pass
#include "vkd/exact_domains.h"
#include "vkd/exact_piece.h"
#include "vkd/exact_rational.h"       // exact rationals and certified filters
#include "vkd/plane_frame.h"
#include "vkd/shadow_arrangement.h"   // shadows, their arrangement, winding numbers

namespace vkd {

namespace exact_detail {

// Counts of one query's work (ExactStats), shared by its receivers across threads.
struct WorkCounters {
  std::atomic<std::size_t> passes{0}, candidates{0}, shadows{0}, arrangements{0}, curves{0}, edges{0};
};

// A receiver: one scene triangle clipped to the box, in its plane frame.
struct Receiver {
  WorkCounters* work = nullptr;  // the query's counters
  std::size_t t = 0;
  bool filters = true;  // ExactOptions::filters: false decides everything exactly (the tests' plain path)
  std::shared_ptr<const PieceFrame> plane;  // its frame, with what its pieces' integrals share
  const PlaneFrame<Q>& frame() const { return plane->frame; }
  QRing ring;             // ccw, in projection coordinates
  // A convex cover of the ring with small rationals (the triangle itself when the box did not
  // cut it, else the box's rectangle in this frame clipped to the triangle's bounding box): the
  // shadow pyramid is built on it, which keeps the exact numbers short. Shadows are later cut
  // to the ring by the exact Boolean difference, so the result does not depend on the cover.
  QRing cover;  // ccw, projection coordinates
  std::vector<Q3> cover3;
  std::vector<Vec3> ring_points;  // when the ring is the whole scene triangle: its vertices, in ring order
  // When the box clipped it: per ring edge (from ring[k] to ring[k + 1]), the scene triangle's
  // edge that it lies on (0: vertices 0, 1; 1: 1, 2; 2: 2, 0), or -1 (on a line of the box).
  std::vector<int> ring_lines;
  // Per ring point (whole or clipped): the triangle's vertex that it is (0..2), or -1 (a cut).
  std::vector<int> ring_vertices;
  std::vector<Halfspace> base;  // the receiver plane's half-spaces N . (q - A) >= 0 and <= 0
  std::array<double, 3> cover_lo, cover_hi;  // bounds of cover3: min of down(), max of up() per axis
  std::vector<IVU3> cover3_iv;  // cover3 and its centroid (the average of its points) as intervals (the pyramid's planes)
  IVU3 cover_centroid_iv;
  std::vector<std::array<IVU, 2>> cover_iv;  // the cover as intervals (the passes' filters)
  GuideReceiver guide;  // the receiver rounded to double, for the guide of each pass (cover_guess.h)
  Domain whole;         // the ring integrated once: the full domain's part, and any view's when it sees all or none of it
};

// Adds the factor, area and pieces of `p` to `d`.
inline void append(Domain& d, const Domain& p) {
  d.factor.add(p.factor);
  d.area.add(p.area);
  d.pieces.insert(d.pieces.end(), p.pieces.begin(), p.pieces.end());
}

// A box around a visible region (the bounds of its vertices' intervals) as a counter-clockwise
// polygon of point intervals; empty when it encloses no area (receiver_split.cpp).
std::vector<IV2> box_around(const VisibleRegion& g);

}  // namespace exact_detail

// The engine's files all work in exact_detail's names (an internal header: nothing outside the
// exact reference sees this).
using namespace exact_detail;

struct ExactReference::Impl {
  const Scene& scene;
  std::vector<IK::Triangle_3> tris;
  std::vector<CGAL::Bbox_3> boxes;  // tris[t].bbox(), once
  AabbTree tree;
  Vec3 scene_extent{0, 0, 0};  // max |q_m| over the scene's vertices: bounds every node box of the tree

  explicit Impl(const Scene& s);

  // Scene triangle t in exact rationals.
  QTri qtri(std::size_t t) const {
    const Triangle& tr = scene.triangles[t];
    return {q3(tr[0]), q3(tr[1]), q3(tr[2])};
  }

  // --- exact_receivers.cpp
  // The scene triangles whose boxes meet b (sorted, each once).
  std::vector<std::size_t> in_bbox(const CGAL::Bbox_3& b) const;

  // The query's receivers: every scene triangle that meets the box lo..hi (exact corners),
  // clipped to it in its plane frame and set up for the passes (cover, pyramid data, base
  // half-spaces, the guide's doubles); degenerate triangles and empty clips are left out.
  std::vector<Receiver> receivers(const Q3& lo, const Q3& hi) const;

  // Integrates K over rings given in the frame (outer ccw, holes cw), adding to a domain.
  // `plane`: the rings' plane (its frame and shared integration data); `box`: the query's box.
  void integrate(const std::shared_ptr<const PieceFrame>& plane, const std::vector<QRing>& rings,
                 const std::shared_ptr<const PieceBox>& box, std::size_t t, bool keep, Domain& d,
                 bool deferred = true) const;
  // The same for a piece's geometry (its rings as rationals, or as enclosures with their
  // rationals made on demand: exact_piece.h's LazyRings; `keep` makes them at once).
  void integrate(const std::shared_ptr<const ExactPieceGeometry>& geom, const std::shared_ptr<const PieceBox>& box,
                 std::size_t t, bool keep, Domain& d, bool deferred) const;

  // --- receiver_shadows.cpp
  // Whether the occluders `few` hide the whole receiver r from v, exactly (cover_check.h); nullopt
  // when the check gives up. Counted as a pass over those candidates.
  std::optional<bool> hidden_by(const Receiver& r, const Vec3& v, const std::vector<std::size_t>& few) const;

  // The candidates of every pass from vd over the receivers rs[b, e) (a block): the triangles
  // whose boxes may meet conv(vd, B) for a box B that holds the receivers' covers. Each pass's
  // pyramid conv(vd, cover) lies inside it, so a triangle whose box certainly misses it (some
  // plane of it excludes the box) certainly misses the pass's pyramid too and casts nothing there;
  // each pass then keeps those whose boxes may meet its own pyramid (box_may_meet, the traversal's
  // test), in place of its own traversal of the scene's tree.
  // `from`: a pool that holds every triangle whose box may meet conv(vd, B) (the candidates of a
  // larger block, B inside its box): filtered by the same test instead of traversing the tree.
  CandidatePool block_candidates(const std::vector<Receiver>& rs, std::size_t b, std::size_t e, const Vec3& vd,
                                 const CandidatePool* from = nullptr) const;

  // The side planes of the pyramid conv(v, P) over a convex polygon P of the receiver plane (its
  // 3-D points, their intervals, and intervals ci that hold its centroid c, the average of its
  // points): one plane through v per edge, oriented to hold c (decided in intervals, else exactly:
  // c is computed only then).
  std::vector<Halfspace> pyramid_sides(const std::vector<Q3>& P, const std::vector<IVU3>& Pi, const IVU3& ci,
                                       const Vec3& vd) const;

  // A box that holds conv(v, P) (outward-rounded bounds of v and of P's points).
  static CGAL::Bbox_3 pyramid_box(const std::vector<Q3>& P, const Q3& v);
  // The same box for P = r.cover3 from the receiver's stored bounds.
  static CGAL::Bbox_3 pyramid_box(const Receiver& r, const Q3& v);

  // Moves to `dropped` the candidates whose boxes certainly miss the pyramid conv(v, W) (on the
  // receiver plane's v side, `base`) over the polygon W = `within` (points as intervals of doubles,
  // lifted to the receiver plane exactly): their shadows certainly miss W (a filter).
  void drop_outside_within(const Receiver& r, const Vec3& vd, const Halfspace& base, const std::vector<IV2>& within,
                           std::vector<std::size_t>& cands, std::vector<std::size_t>& dropped) const;

  // What viewpoint v casts on receiver r (exact; every predicate is CGAL's filtered exact
  // arithmetic on lazy numbers built from the double inputs, no epsilon). Each scene vertex is
  // projected once per (receiver, viewpoint); a cut of an occluder edge by the receiver plane is
  // built once for both triangles sharing that edge, so that their common shadow edge cancels.
  // `carry`: occluders that hid earlier receivers of the block from v, tried first (sorted); the
  // few that hide this one join them when the guide finds them (replace them past kCarryMax).
  // `pool`: the block's candidates (block_candidates) to filter instead of traversing the tree.
  // `within`: a convex counter-clockwise polygon (points as intervals) that holds all of the
  // receiver that matters (an ancestor's pass: a box around what the observer sees of it). A
  // candidate whose shadow certainly misses it (filters, with r.filters) casts nothing that
  // counts. Three stages, each on what the one before leaves: its box misses the pyramid over
  // `within` (drop_outside_within), or its shadow's interval polygon does (in the candidate
  // filter): it goes to out.dropped unprojected, and the guide does not see the former; or, once
  // projected, its shadow does: left out, with out.any set (it overlaps the cover).
  ShadowSet shadows(const Receiver& r, const Vec3& vd, const std::vector<std::size_t>* only = nullptr,
                    std::vector<std::size_t>* carry = nullptr, const CandidatePool* pool = nullptr,
                    const std::vector<IV2>* within = nullptr) const;

  // --- receiver_split.cpp
  // With a seed of known shadow winding (WindingSeed) in a convex fence that holds all that
  // matters, the shadow curves that certainly miss the fence are left out of `curves` and the others
  // are trimmed to a box around it: their crossings outside it were about half of all edges on the
  // Sponza sets (the floor set's first query: 2,689 edges -> 1,592). The fence: a receiver's own
  // ring (the seed its centre), or, on an earlier region `within`, a rectangle around that region
  // (the seed its centre, not on the region's boundary), whose four curves are added; no seed (and
  // `curves` unchanged) where it lies on a shadow's boundary, or on the plain path.
  // `receiver_curves`: the first curves, the receiver's or the region's boundary.
  std::optional<WindingSeed> fence(const Receiver& r, const std::vector<const ShadowSet*>& sets, const VisibleRegion* within,
                                   std::size_t receiver_curves, std::vector<WCurve>& curves) const;

  // The parts of receiver r that no shadow of `sets` covers (visible, into `vis`) and, when `hid`
  // is given, the parts that some shadow covers (into `hid`): one arrangement of the receiver's
  // boundary and the surviving shadow edges, faces labelled by winding numbers.
  // `within`: the region of an earlier arrangement takes the place of the receiver (its boundary
  // edges carry the receiver winding); `region`: where to leave this arrangement's visible region.
  // Returns whether some part is visible.
  bool split_receiver(const Receiver& r, const std::vector<const ShadowSet*>& sets, const std::shared_ptr<const PieceBox>& box,
                      bool keep, Domain* vis, Domain* hid, const VisibleRegion* within = nullptr,
                      VisibleRegion* region = nullptr) const;

  // --- exact_domains.cpp
  // Whether scene triangle t blocks the segment (v, p), exactly (CGAL's filtered orientations):
  // v and p lie strictly on opposite sides of its plane and the line (v, p) meets the closed
  // triangle.
  bool blocks(std::size_t t, const IK::Point_3& v, const IK::Point_3& p) const;
};

}  // namespace vkd
