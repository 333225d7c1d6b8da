// The exact reference: the query (receivers, the visibility of one receiver from a set of
// viewpoints, the gathering of domains). Every predicate is decided exactly: on exact rationals
// (mpq_class), by CGAL's filtered exact predicates on the double inputs, on lazy exact points
// (Epeck), or by the shadow arrangement's interval-then-rational predicates on identified points
// (winding_arrangement.h); vkd's own floating-point filters (exact_rational.h, candidate_traversal.h, the
// interval prefilter in shadows(), the interval stage of cover_check.cpp, whose signs fall back
// to rationals) only skip work that they prove unnecessary, and the kernel
// integrals' MPFR enclosures (exact_piece.h) are made exact wherever they do not decide a
// rounding. No epsilon appears. Exactness ends only when a SqrtSum is rounded for output (see
// exact_number.h) and when piece vertices are rounded to double for display.
#include "vkd/exact_domains.h"

#include "vkd/cgal_kernel.h"
#include "vkd/line_plane.h"
#include "vkd/recipe_point.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <cmath>

#include "vkd/candidate_traversal.h"   // the AABB tree and its polytope traversal
#include "vkd/cover_check.h"           // the exact check of the guide's proposal
#include "vkd/cover_guess.h"           // the double guide of a pass
#include "vkd/exact_piece.h"
#include "vkd/exact_rational.h"        // exact rationals and certified filters
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"
#include "vkd/shadow_arrangement.h"    // shadows, their arrangement, winding numbers

namespace vkd {

namespace {

using namespace exact_detail;

// Bounds (x lo, x hi, y lo, y hi) of a visible region in its receiver's frame (its vertices'
// interval bounds): they hold the region. Empty when they enclose no area.
std::optional<std::array<double, 4>> region_bounds(const VisibleRegion& g) {
  std::array<double, 4> b{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
  for (const auto& e : g.edges)
    for (const EP2* p : {&e.first, &e.second}) {
      const auto& a = CGAL::approx(*p);
      b[0] = std::min(b[0], a.x().inf()), b[1] = std::max(b[1], a.x().sup());
      b[2] = std::min(b[2], a.y().inf()), b[3] = std::max(b[3], a.y().sup());
    }
  if (!(b[0] < b[1] && b[2] < b[3])) return std::nullopt;
  return b;
}

// The same box as a counter-clockwise polygon of point intervals.
std::vector<IV2> box_polygon(const std::array<double, 4>& b) {
  return {{IVU(b[0]), IVU(b[2])}, {IVU(b[1]), IVU(b[2])}, {IVU(b[1]), IVU(b[3])}, {IVU(b[0]), IVU(b[3])}};
}

// A box around a visible region, as box_polygon (empty when it encloses no area).
std::vector<IV2> box_around(const VisibleRegion& g) {
  const std::optional<std::array<double, 4>> b = region_bounds(g);
  return b ? box_polygon(*b) : std::vector<IV2>{};
}

// The box b widened on every side by a power of two near 1/256 of its extent (so that its sides
// stay clear of the edges of what it was drawn around). It holds b: x - m with m > 0 rounds to a
// double <= x, and x + m to one >= x.
std::array<double, 4> widened(const std::array<double, 4>& b) {
  const double m = std::ldexp(1.0, std::ilogb(std::max(b[1] - b[0], b[3] - b[2])) - 8);
  return {b[0] - m, b[1] + m, b[2] - m, b[3] + m};
}

// The box B(x) in exact rationals: centre, corners and inverse half-widths.
struct ExactBox {
  Q3 x, lo, hi, invh;
  std::shared_ptr<const PieceBox> pieces;  // x and invh for the pieces' integrals (exact_piece.h)
  ExactBox(const KernelBox& k, const Vec3& xd) : x(q3(xd)) {
    for (int m = 0; m < 3; ++m) {
      Q h(k.h[m]);
      lo[m] = x[m] - h;
      hi[m] = x[m] + h;
      invh[m] = 1 / h;
    }
    pieces = std::make_shared<const PieceBox>(x, invh);
  }
};

// Receivers per block of the query's passes (ExactReference::query): the carried cover's reach
// and the receivers that share one candidate traversal (32 against 16: the pixel and centroid
// sets 4-7% faster, fewer traversals of the scene's tree).
constexpr std::size_t kCarryBlock = 32;
// The most occluders a block carries: the covers that the guide finds join what is carried
// (fewer passes of a block's hidden receivers reach the guide) until they would exceed this.
constexpr std::size_t kCarryMax = 12;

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
  Q3 cover_centroid;
  std::vector<Vec3> ring_points;  // when the ring is the whole scene triangle: its vertices, in ring order
  std::vector<Halfspace> base;  // the receiver plane's half-spaces N . (q - A) >= 0 and <= 0
  std::vector<IVU3> cover3_iv;  // cover3 and its centroid as intervals (the pyramid's planes)
  IVU3 cover_centroid_iv;
  std::vector<std::array<IVU, 2>> cover_iv;  // the cover as intervals (the passes' filters)
  GuideReceiver guide;  // the receiver rounded to double, for the guide of each pass (cover_guess.h)
  Domain whole;         // the ring integrated once: the full domain's part, and any view's when it sees all or none of it
};

// Adds the factor, area and pieces of `p` to `d`.
void append(Domain& d, const Domain& p) {
  d.factor.add(p.factor);
  d.area.add(p.area);
  d.pieces.insert(d.pieces.end(), p.pieces.begin(), p.pieces.end());
}

}  // namespace

struct ExactReference::Impl {
  const Scene& scene;
  std::vector<IK::Triangle_3> tris;
  AabbTree tree;
  Vec3 scene_extent{0, 0, 0};  // max |q_m| over the scene's vertices: bounds every node box of the tree

  explicit Impl(const Scene& s) : scene(s) {
    for (const Triangle& t : s.triangles)
      for (const Vec3& p : t)
        for (int m = 0; m < 3; ++m) scene_extent[m] = std::max(scene_extent[m], std::fabs(p[m]));
    tris.reserve(s.triangles.size());
    for (const Triangle& t : s.triangles)
      tris.emplace_back(IK::Point_3(t[0][0], t[0][1], t[0][2]), IK::Point_3(t[1][0], t[1][1], t[1][2]),
                        IK::Point_3(t[2][0], t[2][1], t[2][2]));
    tree.insert(tris.begin(), tris.end());
    tree.build();
  }

  QTri qtri(std::size_t t) const {
    const Triangle& tr = scene.triangles[t];
    return {q3(tr[0]), q3(tr[1]), q3(tr[2])};
  }

  std::vector<std::size_t> in_bbox(const CGAL::Bbox_3& b) const {
    std::vector<Primitive::Id> ids;
    tree.all_intersected_primitives(b, std::back_inserter(ids));
    std::vector<std::size_t> out;
    out.reserve(ids.size());
    for (auto it : ids) out.push_back(std::size_t(it - tris.begin()));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Integrates K over rings given in the frame (outer ccw, holes cw), adding to a domain.
  // `plane`: the rings' plane (its frame and shared integration data); `box`: the query's box.
  void integrate(const std::shared_ptr<const PieceFrame>& plane, const std::vector<QRing>& rings,
                 const std::shared_ptr<const PieceBox>& box, std::size_t t, bool keep, Domain& d,
                 bool deferred = true) const {
    if (rings.empty() || rings[0].empty()) return;
    SqrtSum F, A;
    const PlaneFrame<Q>& f = plane->frame;
    auto geom = std::make_shared<const ExactPieceGeometry>(ExactPieceGeometry{plane, rings});
    // The closed form (exact_piece.h): the area and the kernel integral as certified enclosures
    // that become exact only where a rounding or a comparison needs them.
    if (deferred) integrate_rings_deferred(geom, box, F, A);
    else integrate_rings(f, rings, box->x, box->invh, F, A);
    d.factor.add(F);
    d.area.add(A);
    if (keep) {
      DomainPiece piece;
      piece.triangle = t;
      for (const auto& r : rings) {
        std::vector<Vec3> rr;
        for (const auto& p : r) {
          Q3 P = f.lift(p);
          rr.push_back({round_to_double(P[0]), round_to_double(P[1]), round_to_double(P[2])});
        }
        piece.rings.push_back(std::move(rr));
      }
      piece.area = A;
      piece.kernel_integral = F;
      piece.exact = std::move(geom);
      d.pieces.push_back(std::move(piece));
    }
  }

  // Whether the occluders `few` hide the whole receiver r from v, exactly (cover_check.h); nullopt
  // when the check gives up. Counted as a pass over those candidates.
  std::optional<bool> hidden_by(const Receiver& r, const Vec3& v, const std::vector<std::size_t>& few) const {
    if (r.work) {
      ++r.work->passes;
      r.work->candidates += few.size();
    }
    CoverCheck check(r.frame(), r.ring, r.ring_points, v);
    for (std::size_t o : few)
      if (o != r.t && !check.subtract(scene.triangles[o])) return std::nullopt;
    return check.empty();
  }

  // The candidates of every pass from vd over the receivers rs[b, e) (a block): the triangles
  // whose boxes may meet conv(vd, B) for a box B that holds the receivers' covers. Each pass's
  // pyramid conv(vd, cover) lies inside it, so a triangle whose box certainly misses it (some
  // plane of it excludes the box) certainly misses the pass's pyramid too and casts nothing there;
  // each pass then keeps those whose boxes may meet its own pyramid (box_may_meet, the traversal's
  // test), in place of its own traversal of the scene's tree.
  std::vector<std::size_t> block_candidates(const std::vector<Receiver>& rs, std::size_t b, std::size_t e,
                                            const Vec3& vd) const {
    double lo[3], hi[3];
    for (int m = 0; m < 3; ++m) lo[m] = HUGE_VAL, hi[m] = -HUGE_VAL;
    for (std::size_t i = b; i < e; ++i)
      for (const Q3& p : rs[i].cover3)
        for (int m = 0; m < 3; ++m) lo[m] = std::min(lo[m], down(p[m])), hi[m] = std::max(hi[m], up(p[m]));
    // conv(vd, B): the planes of B's faces that vd does not see, and the planes through vd and
    // each edge between a face it sees and one it does not (vd inside or on B: B itself).
    auto corner = [&](int m, int sm, int n, int sn, int c, int sc) {
      Q3 q;
      q[m] = sm ? hi[m] : lo[m], q[n] = sn ? hi[n] : lo[n], q[c] = sc ? hi[c] : lo[c];
      return q;
    };
    auto sees = [&](int m, int sm) { return sm ? vd[m] > hi[m] : vd[m] < lo[m]; };
    std::vector<Halfspace> hs;
    for (int m = 0; m < 3; ++m)
      for (int sm = 0; sm < 2; ++sm)
        if (!sees(m, sm)) {
          Q3 n{0, 0, 0};
          n[m] = sm ? -1 : 1;
          hs.emplace_back(n, corner(m, sm, (m + 1) % 3, 0, (m + 2) % 3, 0));
        }
    const Q3 v = q3(vd), centre{(Q(lo[0]) + hi[0]) / 2, (Q(lo[1]) + hi[1]) / 2, (Q(lo[2]) + hi[2]) / 2};
    for (int m = 0; m < 3; ++m)
      for (int n = m + 1; n < 3; ++n) {
        const int c = 3 - m - n;
        for (int sm = 0; sm < 2; ++sm)
          for (int sn = 0; sn < 2; ++sn)
            if (sees(m, sm) != sees(n, sn)) {  // a horizon edge: along axis c
              const Q3 p0 = corner(m, sm, n, sn, c, 0), p1 = corner(m, sm, n, sn, c, 1);
              Halfspace& h = hs.emplace_back(cross3(sub3(p0, v), sub3(p1, v)), v);
              if (h.eval(centre) < 0) h.flip();
            }
      }
    std::vector<const Halfspace*> planes;
    for (const Halfspace& h : hs) planes.push_back(&h);
    std::vector<std::size_t> out;
    PolytopeTraversal<Primitive, TriIt> trav{
        planes,
        CGAL::Bbox_3(std::min(lo[0], vd[0]), std::min(lo[1], vd[1]), std::min(lo[2], vd[2]), std::max(hi[0], vd[0]),
                     std::max(hi[1], vd[1]), std::max(hi[2], vd[2])),
        tris.begin(), out};
    tree.traversal(PolytopeQuery{}, trav);
    std::sort(out.begin(), out.end());
    return out;
  }

  // The side planes of the pyramid conv(v, P) over a convex polygon P of the receiver plane (its
  // 3-D points, their intervals, its centroid c and c's intervals): one plane through v per edge,
  // oriented to hold c (decided in intervals, else exactly).
  std::vector<Halfspace> pyramid_sides(const std::vector<Q3>& P, const std::vector<IVU3>& Pi, const Q3& c, const IVU3& ci,
                                       const Vec3& vd) const {
    std::vector<Halfspace> planes;
    const std::size_t n = P.size();
    planes.reserve(n);
    std::vector<int> centroid_side(n, 0);
    {
      CGAL::Protect_FPU_rounding<true> upward;
      for (std::size_t e = 0; e < n; ++e) {
        const std::size_t f = (e + 1) % n;
        const Halfspace& h = planes.emplace_back(Halfspace::side(P[e], P[f], Pi[e], Pi[f], vd, scene_extent));
        const IVU g = h.niu[0] * (ci[0] - h.oiu[0]) + h.niu[1] * (ci[1] - h.oiu[1]) + h.niu[2] * (ci[2] - h.oiu[2]);
        centroid_side[e] = g.inf() > 0 ? 1 : g.sup() < 0 ? -1 : 0;
      }
    }
    for (std::size_t e = 0; e < n; ++e)
      if (centroid_side[e] < 0 || (centroid_side[e] == 0 && planes[e].eval(c) < 0)) planes[e].flip();
    return planes;
  }

  // A box that holds conv(v, P) (outward-rounded bounds of v and of P's points).
  static CGAL::Bbox_3 pyramid_box(const std::vector<Q3>& P, const Q3& v) {
    double lo[3], hi[3];
    for (int m = 0; m < 3; ++m) {
      lo[m] = down(v[m]);
      hi[m] = up(v[m]);
      for (const auto& p : P) {
        lo[m] = std::min(lo[m], down(p[m]));
        hi[m] = std::max(hi[m], up(p[m]));
      }
    }
    return CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  }

  // Moves to `dropped` the candidates whose boxes certainly miss the pyramid conv(v, W) (on the
  // receiver plane's v side, `base`) over the polygon W = `within` (points as intervals of doubles,
  // lifted to the receiver plane exactly): their shadows certainly miss W (a filter).
  void drop_outside_within(const Receiver& r, const Vec3& vd, const Halfspace& base, const std::vector<IV2>& within,
                           std::vector<std::size_t>& cands, std::vector<std::size_t>& dropped) const {
    // W's corners (the intervals' lower ends suffice: W's vertices are single doubles) in 3-D.
    std::vector<Q3> w3;
    std::vector<IVU3> w3i;
    Q3 c{0, 0, 0};
    for (const IV2& p : within) {
      const Q3 P = r.frame().lift(QP2{Q(p[0].inf()), Q(p[1].inf())});
      for (int m = 0; m < 3; ++m) c[m] += P[m];
      w3.push_back(P);
      w3i.push_back({ivu(P[0]), ivu(P[1]), ivu(P[2])});
    }
    for (int m = 0; m < 3; ++m) c[m] /= Q(long(w3.size()));
    const std::vector<Halfspace> planes = pyramid_sides(w3, w3i, c, {ivu(c[0]), ivu(c[1]), ivu(c[2])}, vd);
    std::vector<const Halfspace*> all{&base};
    for (const auto& h : planes) all.push_back(&h);
    const CGAL::Bbox_3 region = pyramid_box(w3, q3(vd));
    std::size_t k = 0;
    for (std::size_t o : cands) {
      if (box_may_meet(all, region, tris[o].bbox())) cands[k++] = o;
      else dropped.push_back(o);
    }
    cands.resize(k);
  }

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
                    std::vector<std::size_t>* carry = nullptr, const std::vector<std::size_t>* pool = nullptr,
                    const std::vector<IV2>* within = nullptr) const {
    ShadowSet out;
    const Q3 v = q3(vd);
    const IK::Point_3 vk(vd[0], vd[1], vd[2]);
    const IK::Triangle_3& RT = tris[r.t];
    const CGAL::Orientation vside = CGAL::orientation(RT[0], RT[1], RT[2], vk);
    const Q sv = r.frame().side(v);
    if (sv == 0) {  // the viewpoint is in the receiver's plane: seen edge-on, nothing visible
      out.hides_all = true;
      return out;
    }
    const int sside = sgn(sv);
    if (carry && !carry->empty() && r.filters) {
      // Not tried when a segment from v plainly passes the carried occluders to a point of the
      // receiver (sees_some_point, a hint): they cannot hide all of it then.
      if (!sees_some_point(r.guide, vd, scene.triangles, *carry) && hidden_by(r, vd, *carry) == std::optional<bool>(true)) {
        out.any = true;
        out.hides_all = true;
        return out;
      }
      // Not this one: the carry stays for the next receiver, joined by the cover the guide may find.
    }
    // Pyramid conv(v, cover): the receiver plane (v's side) and one plane through v per edge,
    // oriented to hold the cover's centroid (decided in intervals, else exactly).
    const std::vector<Halfspace> planes = pyramid_sides(r.cover3, r.cover3_iv, r.cover_centroid, r.cover_centroid_iv, vd);
    const Halfspace& base = r.base[sside > 0 ? 0 : 1];
    // Conservative candidates: triangles whose boxes meet the pyramid's bounding box.
    const CGAL::Bbox_3 region = pyramid_box(r.cover3, v);
    std::vector<const Halfspace*> all_planes;  // pruning by the certified box bound (a filter)
    if (r.filters) {
      all_planes.push_back(&base);
      for (const auto& h : planes) all_planes.push_back(&h);
    }
    std::vector<std::size_t> cands;
    if (only) {
      cands = *only;
    } else if (pool && r.filters) {
      for (std::size_t o : *pool)
        if (box_may_meet(all_planes, region, tris[o].bbox())) cands.push_back(o);
    } else {
      PolytopeTraversal<Primitive, TriIt> trav{all_planes, region, tris.begin(), cands};
      tree.traversal(PolytopeQuery{}, trav);
      std::sort(cands.begin(), cands.end());
    }
    if (within && r.filters) drop_outside_within(r, vd, base, *within, cands, out.dropped);
    if (r.work) {
      ++r.work->passes;
      r.work->candidates += cands.size();
    }
    if (cands.empty()) return out;
    // A guide in double precision (decides nothing), on the candidates (cover_guess clips each to
    // the pyramid itself): when their shadows seem to cover the receiver, the few that seem to do
    // it are tried first, by the exact cover check (no point constructed) or, if that gives up, by
    // their exact shadows' arrangement. If they leave no part of the receiver visible, no part is
    // visible from v at all (the visible part only shrinks as shadows are added), and no candidate
    // goes through the filters below or is projected. Before the filters: a receiver that the
    // guide hides costs their work on every candidate otherwise (the pixel and centroid sets: 45 us
    // a pass, a third of a hidden receiver's).
    // (Unless a segment from v plainly reaches a point of the receiver past every candidate: the
    // guide could only fail then.)
    if (!only && r.filters && cands.size() >= kGuideMinCandidates) {
      const bool plainly_seen = sees_some_point(r.guide, vd, scene.triangles, cands);
      if (const std::optional<std::vector<std::size_t>> few =
              plainly_seen ? std::nullopt : cover_guess(r.guide, vd, scene.triangles, cands)) {
        // First without constructing a point (cover_check.h): decided unless the pieces multiply.
        const std::optional<bool> hidden = hidden_by(r, vd, *few);
        if (hidden == std::optional<bool>(true)) {
          if (carry) {
            std::vector<std::size_t> u;
            std::set_union(carry->begin(), carry->end(), few->begin(), few->end(), std::back_inserter(u));
            *carry = u.size() <= kCarryMax ? std::move(u) : *few;
          }
          out.any = true;
          out.hides_all = true;
          return out;
        }
        if (!hidden) {  // the pieces multiplied: the few's exact shadows, arranged
          ShadowSet s = shadows(r, vd, &*few);
          if (!s.hides_all && !split_receiver(r, {&s}, nullptr, false, nullptr, nullptr)) {
            s.hides_all = true;
            s.net.clear();
          }
          if (s.hides_all) {
            if (carry) *carry = *few;
            return s;
          }
        }
        // Decided and something is left: the few do not hide the receiver; every candidate is
        // projected below.
      }
    }

    const int fi = r.frame().i, fj = r.frame().j;
    // The candidates' interval filters run unprotected (IVU) under upward-rounding scopes that
    // hold no CGAL predicate and no plain double arithmetic (exact_rational.h).
    const std::vector<std::array<IVU, 2>>& cover_iv = r.cover_iv;
    const Halfspace& side_of_plane = r.base[0];  // s(q) = N . (q - A), in intervals: eval_up
    IVU svi;
    {
      CGAL::Protect_FPU_rounding<true> upward;
      svi = side_of_plane.eval_up(vd);
    }
    // Every candidate through the certified filters and the exact orientations first; the
    // survivors (their shadows may meet the cover with area) go to the exact projection below.
    struct Live {
      std::size_t o;
      CGAL::Orientation os[3];
      bool certain_below;
      bool misses_within;  // its shadow certainly misses `within`
    };
    std::vector<Live> live;
    for (std::size_t o : cands) {
      if (o == r.t) continue;
      // Cheap certified rejections first (interval filter; anything undecided goes on to the
      // exact code below): entirely behind the receiver plane, or entirely outside one side
      // plane of the pyramid.
      const Triangle& od = scene.triangles[o];
      auto certainly_negative = [&](const Halfspace& h) {
        return h.eval_up(od[0]).sup() < 0 && h.eval_up(od[1]).sup() < 0 && h.eval_up(od[2]).sup() < 0;
      };
      if (r.filters) {
        CGAL::Protect_FPU_rounding<true> upward;
        if (certainly_negative(base)) continue;
        bool outside = false;
        for (const auto& h : planes)
          if (certainly_negative(h)) {
            outside = true;
            break;
          }
        if (outside) continue;
      }
      // Exact orientation predicates on the double inputs (CGAL, filtered): degenerate
      // occluders, occluders whose plane contains v, and occluders coplanar with the receiver
      // never block.
      const IK::Triangle_3& OT = tris[o];
      if (CGAL::collinear(OT[0], OT[1], OT[2])) continue;                          // no area
      if (CGAL::orientation(OT[0], OT[1], OT[2], vk) == CGAL::COPLANAR) continue;  // meets (v, p) only at v
      CGAL::Orientation os[3];
      for (int k = 0; k < 3; ++k) os[k] = CGAL::orientation(RT[0], RT[1], RT[2], OT[k]);
      if (os[0] == CGAL::COPLANAR && os[1] == CGAL::COPLANAR && os[2] == CGAL::COPLANAR) continue;  // coplanar with the receiver
      // No vertex strictly on v's side: the occluder lies in the closed half-space behind the
      // plane, and its part in front is empty (at most an edge or a vertex on the plane).
      if (os[0] != vside && os[1] != vside && os[2] != vside) continue;
      // Does the occluder stay strictly below v's level (0 <= s(q) < s(v) on v's side)? Then
      // its part in front of the receiver plane projects from v as a whole, with no clipping by
      // the pyramid: the arrangement restricts shadows to the receiver.
      // First in interval arithmetic (a filter: it only ever skips an occluder whose shadow
      // certainly misses the cover; anything undecided goes on to the exact code).
      bool certain_below = r.filters, misses_within = false;
      if (r.filters) {
        CGAL::Protect_FPU_rounding<true> upward;
        IVU si[3];
        for (int k = 0; k < 3; ++k) {
          si[k] = side_of_plane.eval_up(od[k]);
          if (os[k] == vside) {
            const IVU d = (svi - si[k]) * IVU(double(sside));
            certain_below = certain_below && d.inf() > 0;
          }
        }
        if (certain_below) {
          // The base-clipped occluder's vertices, projected, as intervals.
          std::vector<std::array<IVU, 2>> P;
          bool defined = true;  // false when a denominator's interval holds 0: the filter then says nothing
          auto proj = [&](const Vec3& a, const IVU& sa, const Vec3& b, const IVU& sb) {  // (b sa - a sb) / (sa - sb)
            const IVU den = sa - sb;
            if (!(den.inf() > 0 || den.sup() < 0)) {
              defined = false;
              return std::array<IVU, 2>{IVU(0), IVU(0)};
            }
            return std::array<IVU, 2>{(IVU(b[fi]) * sa - IVU(a[fi]) * sb) / den, (IVU(b[fj]) * sa - IVU(a[fj]) * sb) / den};
          };
          for (int k = 0; k < 3; ++k) {
            const int l = (k + 1) % 3;
            if (os[k] == CGAL::COPLANAR) P.push_back({IVU(od[k][fi]), IVU(od[k][fj])});
            else if (os[k] == vside) P.push_back(proj(vd, svi, od[k], si[k]));
            if ((os[k] == vside && os[l] == -vside) || (os[k] == -vside && os[l] == vside))
              P.push_back(proj(od[k], si[k], od[l], si[l]));
          }
          IVU a2(0);
          for (std::size_t k = 0; k < P.size(); ++k) {
            const auto &a = P[k], &b = P[(k + 1) % P.size()];
            a2 += a[0] * b[1] - a[1] * b[0];
          }
          if (defined && P.size() >= 3 && (a2.inf() > 0 || a2.sup() < 0)) {
            if (a2.sup() < 0) std::reverse(P.begin(), P.end());
            auto outside = [&](const std::array<IVU, 2>& a, const std::array<IVU, 2>& b, const std::array<IVU, 2>& p) {
              return orient_iv(a, b, p).sup() <= 0;  // certainly on the closed outer side
            };
            if (edge_separates(P, cover_iv, outside) || edge_separates(cover_iv, P, outside))
              continue;  // certainly misses the cover
            misses_within = within && (edge_separates(P, *within, outside) || edge_separates(*within, P, outside));
          }
        }
      }
      // Not certainly below v's level: the pyramid clip in intervals; most of these occluders pass
      // by the pyramid, the clip leaves nothing (the exact clip below would leave nothing too, and
      // an occluder that is in fact below would project to a shadow without area on the cover).
      if (r.filters && !certain_below) {
        CGAL::Protect_FPU_rounding<true> upward;
        if (clip3_certainly_empty(od, all_planes)) continue;  // all_planes: base, then the sides, as clip3 below
      }
      live.push_back({o, {os[0], os[1], os[2]}, certain_below, misses_within});
    }
    if (live.empty()) return out;
    // Projected vertices are lazy exact numbers (CGAL Epeck): an interval now, the exact rational
    // only if a predicate's filter fails or the point ends on a piece that is integrated.
    std::vector<EP2> cover;
    for (const auto& p : r.cover) cover.push_back(ep2(p));
    std::vector<EP2> ring;
    for (const auto& p : r.ring) ring.push_back(ep2(p));

    std::map<Vec3, int> vertex_id;                   // scene vertex -> its projection
    std::map<std::pair<Vec3, Vec3>, int> cut_id;     // scene edge (its ends, sorted) -> its cut by the plane
    const std::array<EFT, 3> Ne{EFT(r.frame().N[0]), EFT(r.frame().N[1]), EFT(r.frame().N[2])};
    const std::array<EFT, 3> Ae{EFT(r.frame().A[0]), EFT(r.frame().A[1]), EFT(r.frame().A[2])};
    std::map<Vec3, EFT> side_of;  // s(q) = N . (q - A), lazily exact
    auto side_cached = [&](const Vec3& q) -> const EFT& {
      auto it = side_of.find(q);
      if (it == side_of.end())
        it = side_of.emplace(q, Ne[0] * (EFT(q[0]) - Ae[0]) + Ne[1] * (EFT(q[1]) - Ae[1]) + Ne[2] * (EFT(q[2]) - Ae[2])).first;
      return it->second;
    };
    const EFT sve = side_cached(vd);
    // The point of the line (a, b) in the receiver plane, given s(a) != s(b) (decided exactly by
    // the caller, so the line meets the plane in one point): p_m = (b_m s(a) - a_m s(b)) /
    // (s(a) - s(b)) (m = fi, fj, invariant to the scale of s). A lazy point: intervals now (s by
    // the plane's interval evaluation), its rational computed in one go (LinePlane::meet, integer
    // arithmetic on the doubles) when some predicate or the integration asks for it.
    const auto plane_q = std::make_shared<const LinePlane>(r.frame().N, r.frame().A, fi, fj);
    auto on_plane = [&](const Vec3& a, const Vec3& b) {
      {
        CGAL::Protect_FPU_rounding<true> upward;
        const IVU sa = side_of_plane.eval_up(a), sb = side_of_plane.eval_up(b), den = sa - sb;
        if (den.inf() > 0 || den.sup() < 0)
          return recipe_point((IVU(b[fi]) * sa - IVU(a[fi]) * sb) / den, (IVU(b[fj]) * sa - IVU(a[fj]) * sb) / den,
                              [plane_q, a, b] { return plane_q->meet(a, b); });
      }
      // The intervals do not show the ends at different levels: the rational at once.
      const QP2 e = plane_q->meet(a, b);
      return EP2(EFT(e[0]), EFT(e[1]));
    };

    for (const Live& c : live) {
      const std::size_t o = c.o;
      if (c.misses_within) {
        out.dropped.push_back(o);
        continue;
      }
      const Triangle& od = scene.triangles[o];
      const CGAL::Orientation* os = c.os;
      const bool certain_below = c.certain_below;
      bool below = certain_below;
      for (int k = 0; k < 3 && !certain_below && below; ++k)
        if (os[k] == vside) below = CGAL::sign(sve - side_cached(od[k])) == CGAL::Sign(sside);
      std::vector<int> poly;  // point ids, in the occluder's vertex order
      if (below) {
        int vid[3];
        for (int k = 0; k < 3; ++k) {
          auto it = vertex_id.find(od[k]);
          if (it == vertex_id.end()) {
            int id = -1;  // behind: never projected (cut away below)
            if (os[k] == CGAL::COPLANAR)  // on the plane: its own projection, for every viewpoint
              id = out.point(EP2(EFT(od[k][fi]), EFT(od[k][fj])), ShadowSet::Key{od[k], od[k]});
            else if (os[k] == vside)
              // Central projection from v: p = v + (q - v) s(v) / (s(v) - s(q)), s(q) < s(v): the
              // point of the line (v, q) in the plane.
              id = out.point(on_plane(vd, od[k]));
            it = vertex_id.emplace(od[k], id).first;
          }
          vid[k] = it->second;
        }
        // The part on v's side of the receiver plane (Sutherland-Hodgman, one plane).
        auto key = [&](int k) { return vertex_id.find(od[k])->first; };
        for (int k = 0; k < 3; ++k) {
          const int l = (k + 1) % 3;
          if (os[k] != -vside) poly.push_back(vid[k]);
          if ((os[k] == vside && os[l] == -vside) || (os[k] == -vside && os[l] == vside)) {
            // The edge's cut by the plane: q = p + (r - p) s(p) / (s(p) - s(r)), on the plane.
            const Vec3 &P = key(k), &R = key(l);
            const std::pair<Vec3, Vec3> pr = P < R ? std::make_pair(P, R) : std::make_pair(R, P);
            auto it = cut_id.find(pr);
            if (it == cut_id.end()) {
              EP2 c = on_plane(pr.first, pr.second);
              it = cut_id.emplace(pr, out.point(std::move(c), pr)).first;
            }
            poly.push_back(it->second);
          }
        }
      } else {
        // Crosses v's level: clip by the pyramid in 3-D (exact rationals), then project.
        QTri ot = qtri(o);
        std::vector<Q3> p3 = {ot[0], ot[1], ot[2]};
        p3 = clip3(p3, base);
        for (const auto& h : planes) {
          if (p3.size() < 3) break;
          p3 = clip3(p3, h);
        }
        if (p3.size() < 3) continue;
        // Inside the pyramid s(q) lies between 0 and s(v) and equals s(v) only at v, which is
        // not on the occluder (its plane does not contain v): the division is safe.
        for (const auto& q : p3) {
          const Q ratio = sv / (sv - r.frame().side(q));
          poly.push_back(out.exact_point({v[fi] + (q[fi] - v[fi]) * ratio, v[fj] + (q[fj] - v[fj]) * ratio}));
        }
      }
      // Drop repeated ids, then the orientation (exact sign of the area).
      std::vector<int> ids;
      for (int id : poly)
        if (ids.empty() || ids.back() != id) ids.push_back(id);
      while (ids.size() > 1 && ids.front() == ids.back()) ids.pop_back();
      if (ids.size() < 3) continue;
      // The orientation and the overlap with the cover: on the points' interval approximations
      // (one upward-rounding scope) when those decide, else on the lazy exact numbers.
      std::vector<IV2> shi;
      for (int id : ids) {
        const auto ap = CGAL::approx(out.points[std::size_t(id)]);
        shi.push_back({ap.x(), ap.y()});
      }
      CGAL::Sign sa = CGAL::ZERO;
      std::optional<bool> overlaps, meets_within;
      if (r.filters) {
        CGAL::Protect_FPU_rounding<true> upward;
        IVU a2(0);
        for (std::size_t k = 0; k < shi.size(); ++k) {
          const IV2 &a = shi[k], &b = shi[(k + 1) % shi.size()];
          a2 += a[0] * b[1] - a[1] * b[0];
        }
        sa = a2.inf() > 0 ? CGAL::POSITIVE : a2.sup() < 0 ? CGAL::NEGATIVE : CGAL::ZERO;
        if (sa == CGAL::NEGATIVE) std::reverse(shi.begin(), shi.end());
        if (sa != CGAL::ZERO) overlaps = overlap_with_area_iv(shi, cover_iv);
        if (sa != CGAL::ZERO && within) meets_within = overlap_with_area_iv(shi, *within);
      }
      if (sa == CGAL::ZERO) {  // undecided (or the plain path): exactly
        EFT a2 = 0;
        for (std::size_t k = 0; k < ids.size(); ++k) {
          const EP2 &a = out.points[std::size_t(ids[k])], &b = out.points[std::size_t(ids[(k + 1) % ids.size()])];
          a2 += a.x() * b.y() - a.y() * b.x();
        }
        sa = CGAL::sign(a2);
      }
      if (sa == CGAL::ZERO) continue;  // seen edge-on: no area
      if (sa == CGAL::NEGATIVE) std::reverse(ids.begin(), ids.end());
      std::vector<EP2> sh;
      for (int id : ids) sh.push_back(out.points[std::size_t(id)]);
      if (!overlaps) overlaps = overlap_with_area(sh, cover);
      if (!*overlaps) continue;  // its shadow misses the receiver's cover
      out.any = true;
      if (meets_within == std::optional<bool>(false)) continue;  // it misses all that matters
      // A convex shadow that contains every receiver vertex hides the whole receiver.
      bool covers = true;
      for (std::size_t e = 0; e < sh.size() && covers; ++e)
        for (const EP2& p : ring)
          if (orient(sh[e], sh[(e + 1) % sh.size()], p) < 0) {
            covers = false;
            break;
          }
      if (covers) {
        out.hides_all = true;
        out.net.clear();
        return out;
      }
      out.add_ring(ids);
      if (r.work) ++r.work->shadows;
    }
    return out;
  }

  // With a seed of known shadow winding (WindingSeed) in a convex fence that holds all that
  // matters, the shadow curves that certainly miss the fence are left out of `curves` and the others
  // are trimmed to a box around it: their crossings outside it were about half of all edges on the
  // Sponza sets (the floor set's first query: 2,689 edges -> 1,592). The fence: a receiver's own
  // ring (the seed its centre), or, on an earlier region `within`, a rectangle around that region
  // (the seed its centre, not on the region's boundary), whose four curves are added; no seed (and
  // `curves` unchanged) where it lies on a shadow's boundary, or on the plain path.
  // `receiver_curves`: the first curves, the receiver's or the region's boundary.
  std::optional<WindingSeed> fence(const Receiver& r, const std::vector<const ShadowSet*>& sets, const VisibleRegion* within,
                                   std::size_t receiver_curves, std::vector<WCurve>& curves) const {
    if (!r.filters) return std::nullopt;
    std::array<double, 4> b;  // a box that holds the fence
    QP2 centre;
    std::vector<IV2> fence_iv;  // the fence's corners as intervals (counter-clockwise)
    if (within) {
      const std::optional<std::array<double, 4>> rb = region_bounds(*within);
      if (!rb) return std::nullopt;
      b = widened(*rb);
      centre = {(Q(b[0]) + b[1]) / 2, (Q(b[2]) + b[3]) / 2};
      fence_iv = box_polygon(b);
      // The centre on no edge of the region (on none of their lines, to be simple).
      const EP2 c = ep2(centre);
      const auto& ci = CGAL::approx(c);
      for (std::size_t i = 0; i < receiver_curves; ++i) {
        const auto &p = CGAL::approx(curves[i].a), &q = CGAL::approx(curves[i].b);
        bool decided;
        {
          CGAL::Protect_FPU_rounding<true> upward;
          const IVU o = orient_iv(p, q, ci);
          decided = o.inf() > 0 || o.sup() < 0;
        }
        if (!decided && CGAL::orientation(curves[i].a, curves[i].b, c) == CGAL::COLLINEAR) return std::nullopt;
      }
    } else {  // the cover's bounds; the centroid of the ring's vertices (convex: strictly inside)
      b = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
      for (const auto& p : r.cover_iv)
        for (int m = 0; m < 2; ++m) b[2 * m] = std::min(b[2 * m], p[m].inf()), b[2 * m + 1] = std::max(b[2 * m + 1], p[m].sup());
      centre = {0, 0};
      for (const auto& p : r.ring) centre[0] += p[0], centre[1] += p[1];
      centre[0] /= Q(long(r.ring.size())), centre[1] /= Q(long(r.ring.size()));
      for (const auto& p : r.ring) fence_iv.push_back({ivu(p[0]), ivu(p[1])});
    }
    const EP2 c = ep2(centre);
    int w = 0;
    for (const ShadowSet* s : sets) {
      const std::optional<int> ws = s->winding_at(c);
      if (!ws) return std::nullopt;
      w += *ws;
    }
    if (within) {  // the rectangle's sides as fence curves (exact doubles)
      const std::array<EP2, 4> corner{EP2(EFT(b[0]), EFT(b[2])), EP2(EFT(b[1]), EFT(b[2])), EP2(EFT(b[1]), EFT(b[3])),
                                      EP2(EFT(b[0]), EFT(b[3]))};
      for (std::size_t k = 0; k < 4; ++k) curves.push_back({corner[k], corner[(k + 1) % 4], Winding{0, 0, 1}, std::nullopt});
    }
    // The shadow curves trimmed to the box widened once more (their ends then stay clear of the
    // fence's edges): nothing inside the fence changes.
    const std::array<double, 4> trim = widened(b);
    std::size_t k = 0;
    CGAL::Protect_FPU_rounding<true> upward;
    for (std::size_t i = 0; i < curves.size(); ++i) {
      const WCurve& cv = curves[i];
      const bool shadow_only = cv.w.receiver == 0 && cv.w.fence == 0;
      const auto &p = CGAL::approx(cv.a), &q = CGAL::approx(cv.b);
      bool misses = shadow_only &&
                    ((p.x().sup() < b[0] && q.x().sup() < b[0]) || (p.x().inf() > b[1] && q.x().inf() > b[1]) ||
                     (p.y().sup() < b[2] && q.y().sup() < b[2]) || (p.y().inf() > b[3] && q.y().inf() > b[3]));
      // Or both ends certainly on the outer side of one edge line of the (convex) fence.
      for (std::size_t e = 0; e < fence_iv.size() && shadow_only && !misses; ++e) {
        const IV2 &u = fence_iv[e], &v = fence_iv[(e + 1) % fence_iv.size()];
        misses = orient_iv(u, v, p).sup() < 0 && orient_iv(u, v, q).sup() < 0;
      }
      if (misses) continue;
      if (k != i) curves[k] = std::move(curves[i]);
      if (shadow_only) trim_to_rectangle(curves[k], trim);
      ++k;
    }
    curves.resize(k);
    return WindingSeed{c, w};
  }

  // The parts of receiver r that no shadow of `sets` covers (visible, into `vis`) and, when `hid`
  // is given, the parts that some shadow covers (into `hid`): one arrangement of the receiver's
  // boundary and the surviving shadow edges, faces labelled by winding numbers.
  // `within`: the region of an earlier arrangement takes the place of the receiver (its boundary
  // edges carry the receiver winding); `region`: where to leave this arrangement's visible region.
  // Returns whether some part is visible.
  bool split_receiver(const Receiver& r, const std::vector<const ShadowSet*>& sets, const std::shared_ptr<const PieceBox>& box,
                      bool keep, Domain* vis, Domain* hid, const VisibleRegion* within = nullptr,
                      VisibleRegion* region = nullptr) const {
    bool none = true;
    for (const ShadowSet* s : sets) {
      if (s->hides_all) {
        if (hid) append(*hid, r.whole);
        return false;
      }
      none = none && s->no_edges();
    }
    if (none) {
      if (vis) append(*vis, r.whole);
      return true;
    }
    std::vector<WCurve> curves;
    std::map<ShadowSet::Key, EP2> canon;  // one object per viewpoint-independent point across the sets
    // A receiver's own ring is also the fence of a seeded walk (below); an earlier region is not
    // (it need not be connected).
    auto receiver_edge = [&](const EP2& a, const EP2& b) {  // inside on its left
      curves.push_back({a, b, Winding{0, 1, within ? 0 : 1}, std::nullopt});
    };
    if (within) {
      canon = within->canon;
      for (const auto& e : within->edges) receiver_edge(e.first, e.second);
    } else {
      std::vector<EP2> ring;
      for (const auto& p : r.ring) ring.push_back(ep2(p));
      for (std::size_t k = 0; k < ring.size(); ++k) receiver_edge(ring[k], ring[(k + 1) % ring.size()]);
    }
    const std::size_t receiver_curves = curves.size();
    for (const ShadowSet* s : sets) s->curves(curves, canon);
    const std::optional<WindingSeed> seed = fence(r, sets, within, receiver_curves, curves);
    WindingFaces arr;
    winding_faces(curves, arr, seed);
    if (r.work) {
      ++r.work->arrangements;
      r.work->curves += arr.curves;
      r.work->edges += arr.edges;
    }
    WindingContext& pts = arr.points;
    // A face's ring without its collinear vertices (decided exactly; a dropped vertex that no
    // predicate needed exactly is never evaluated), in exact rationals.
    auto ring_of = [&](const std::vector<int>& ids) {
      QRing q;
      for (int i : simplify_ring(ids, [&](int a, int b, int c) { return pts.collinear(a, b, c); })) q.push_back(pts.exact(i));
      return q;
    };
    if (region) {
      region->valid = true;
      region->canon = std::move(canon);
    }
    bool visible = false;
    for (const WindingFace& f : arr.faces) {
      const Region g = f.region;
      visible = visible || g == Region::Visible;
      if (region && g == Region::Visible) {  // the face lies on the left of each of its edges
        auto add = [&](const std::vector<int>& ids) {
          for (std::size_t k = 0; k < ids.size(); ++k) region->edges.emplace_back(pts.object(ids[k]), pts.object(ids[(k + 1) % ids.size()]));
        };
        for (const auto& c : f.outer) add(c);
        for (const auto& c : f.holes) add(c);
      }
      Domain* d = g == Region::Visible ? vis : g == Region::Hidden ? hid : nullptr;
      if (!d) continue;
      std::vector<QRing> rings;
      for (const auto& c : f.outer) rings.push_back(ring_of(c));
      if (rings.empty() || rings[0].empty()) continue;
      for (const auto& c : f.holes) {
        QRing h = ring_of(c);
        if (!h.empty()) rings.push_back(std::move(h));
      }
      integrate(r.plane, rings, box, r.t, keep, *d, r.filters);
    }
    return visible;
  }

  // Clips every candidate triangle to the box lo..hi.
  std::vector<Receiver> receivers(const Q3& lo, const Q3& hi) const {
    std::vector<Receiver> rs;
    CGAL::Bbox_3 bb(down(lo[0]), down(lo[1]), down(lo[2]), up(hi[0]), up(hi[1]), up(hi[2]));
    // Is a double coordinate within [lo_m, hi_m]? The bounds as double intervals decide almost
    // always; a coordinate within one ulp of a bound is compared exactly.
    double lo_d[3][2], hi_d[3][2];
    for (int m = 0; m < 3; ++m) {
      lo_d[m][0] = down(lo[m]), lo_d[m][1] = up(lo[m]);
      hi_d[m][0] = down(hi[m]), hi_d[m][1] = up(hi[m]);
    }
    auto above_lo = [&](const Vec3& p, int m) { return p[m] > lo_d[m][1] || (p[m] >= lo_d[m][0] && Q(p[m]) >= lo[m]); };
    auto below_hi = [&](const Vec3& p, int m) { return p[m] < hi_d[m][0] || (p[m] <= hi_d[m][1] && Q(p[m]) <= hi[m]); };
    const std::vector<std::size_t> ids = in_bbox(bb);
    rs.reserve(ids.size());  // built in place: a Receiver is costly to move
    for (std::size_t t : ids) {
      if (!rs.empty() && !rs.back().plane) rs.pop_back();  // the last one was dropped (plane is set last, on the ones kept)
      Receiver& r = rs.emplace_back();
      r.t = t;
      QTri tr = qtri(t);
      PlaneFrame<Q> f;
      if (!f.init(tr)) continue;  // degenerate triangle: zero area
      const QRing tri_ring = f.ccw_ring(tr);
      const Triangle& td = scene.triangles[t];
      // A triangle inside the closed box is its own clipped ring: the six half-planes keep every
      // vertex and cut nothing, and a non-degenerate triangle has no repeated or collinear vertex
      // in its frame (the projection along the largest |N_k| is a bijection of its plane).
      // keeps[m][s]: every vertex (so the whole triangle) is on the inner side of the box's plane
      // of axis m, side s, which therefore cuts nothing (skipped by the clip).
      std::array<std::array<bool, 2>, 3> keeps;
      bool whole = true;
      for (int m = 0; m < 3; ++m) {
        keeps[m][0] = above_lo(td[0], m) && above_lo(td[1], m) && above_lo(td[2], m);
        keeps[m][1] = below_hi(td[0], m) && below_hi(td[1], m) && below_hi(td[2], m);
        whole = whole && keeps[m][0] && keeps[m][1];
      }
      QRing ring = whole ? tri_ring : simplify_ring(f.clip_to_box(tri_ring, lo, hi, keeps));
      if (ring.empty() || (!whole && ring_area2(ring) == 0)) continue;
      // (!whole: some vertex lies outside the box, so the clipped ring is not the triangle's.)
      GuideReceiver& g = r.guide;
      const bool swapped = f.N[f.k] < 0;  // ccw_ring's order: 0, 2, 1
      if (whole) {  // the lifts of the triangle's own ring are its vertices, in ring order
        r.cover = tri_ring;
        r.cover3 = {tr[0], swapped ? tr[2] : tr[1], swapped ? tr[1] : tr[2]};
        r.ring_points = {td[0], swapped ? td[2] : td[1], swapped ? td[1] : td[2]};
        r.cover_centroid = {0, 0, 0};
        for (const Q3& P : r.cover3)
          for (int m = 0; m < 3; ++m) r.cover_centroid[m] += P[m];
        for (int m = 0; m < 3; ++m) r.cover_centroid[m] /= 3;
        g.ring3 = r.ring_points;
      } else {
        Q a0 = std::max(lo[f.i], std::min({tri_ring[0][0], tri_ring[1][0], tri_ring[2][0]}));
        Q a1 = std::min(hi[f.i], std::max({tri_ring[0][0], tri_ring[1][0], tri_ring[2][0]}));
        Q b0 = std::max(lo[f.j], std::min({tri_ring[0][1], tri_ring[1][1], tri_ring[2][1]}));
        Q b1 = std::min(hi[f.j], std::max({tri_ring[0][1], tri_ring[1][1], tri_ring[2][1]}));
        // The lift is affine: the centroid of the lifted corners is the lift of the rectangle's centre.
        r.cover_centroid = f.lift({(a0 + a1) / 2, (b0 + b1) / 2});
        r.cover = {{a0, b0}, {a1, b0}, {a1, b1}, {a0, b1}};
        for (const auto& p : r.cover) r.cover3.push_back(f.lift(p));
        // The guide's ring in 3-D: lifted in double (a hint, cover_guess.h).
        const double al = f.alpha.get_d(), be = f.beta.get_d(), ga = f.gamma.get_d();
        for (const auto& p : ring) {
          Vec3 q;
          q[f.i] = p[0].get_d(), q[f.j] = p[1].get_d();
          q[f.k] = al * q[f.i] + be * q[f.j] + ga;
          g.ring3.push_back(q);
        }
      }
      r.ring = std::move(ring);
      for (const auto& p : r.cover) r.cover_iv.push_back({ivu(p[0]), ivu(p[1])});
      for (const Q3& P : r.cover3) r.cover3_iv.push_back({ivu(P[0]), ivu(P[1]), ivu(P[2])});
      for (int m = 0; m < 3; ++m) r.cover_centroid_iv[m] = ivu(r.cover_centroid[m]);
      r.base.emplace_back(f.N, f.A);
      r.base.emplace_back(Q3{-f.N[0], -f.N[1], -f.N[2]}, f.A);
      g.triangle = t;
      g.i = f.i, g.j = f.j;
      for (int m = 0; m < 3; ++m) g.N[m] = f.N[m].get_d(), g.A[m] = f.A[m].get_d();
      for (const auto& p : r.ring) g.ring.push_back({p[0].get_d(), p[1].get_d()});
      r.plane = std::make_shared<const PieceFrame>(std::move(f));  // last: marks r as kept
    }
    if (!rs.empty() && !rs.back().plane) rs.pop_back();
    return rs;
  }

  bool blocks(std::size_t t, const IK::Point_3& v, const IK::Point_3& p) const {
    const IK::Triangle_3& T = tris[t];
    const auto o1 = CGAL::orientation(T[0], T[1], T[2], v);
    const auto o2 = CGAL::orientation(T[0], T[1], T[2], p);
    if (o1 == CGAL::COPLANAR || o2 == CGAL::COPLANAR || o1 == o2) return false;
    const auto s1 = CGAL::orientation(v, p, T[0], T[1]);
    const auto s2 = CGAL::orientation(v, p, T[1], T[2]);
    const auto s3 = CGAL::orientation(v, p, T[2], T[0]);
    const bool has_pos = s1 == CGAL::POSITIVE || s2 == CGAL::POSITIVE || s3 == CGAL::POSITIVE;
    const bool has_neg = s1 == CGAL::NEGATIVE || s2 == CGAL::NEGATIVE || s3 == CGAL::NEGATIVE;
    return !(has_pos && has_neg);
  }
};

std::vector<double> rounded_factors(const ExactQueryResult& r) {
  std::vector<double> v{r.full.factor.to_double()};
  if (r.observer) {
    v.push_back(r.observer->factor.to_double());
    for (const auto& d : r.ancestors) v.push_back(d.factor.to_double());
  }
  return v;
}

ExactReference::ExactReference(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
ExactReference::~ExactReference() = default;
const Scene& ExactReference::scene() const { return impl_->scene; }

bool ExactReference::visible(const Vec3& v, const Vec3& p, const std::vector<std::size_t>& exclude) const {
  IK::Point_3 a(v[0], v[1], v[2]), b(p[0], p[1], p[2]);
  if (a == b) return true;
  IK::Segment_3 seg(a, b);
  std::vector<Primitive::Id> ids;
  impl_->tree.all_intersected_primitives(seg, std::back_inserter(ids));
  for (auto it : ids) {
    std::size_t t = std::size_t(it - impl_->tris.begin());
    if (std::find(exclude.begin(), exclude.end(), t) != exclude.end()) continue;
    if (!impl_->blocks(t, a, b)) continue;
    // Coplanar neighbours of an excluded triangle (the one an endpoint lies on) do not block
    // either: an endpoint rounded to double may sit a hair behind their common plane.
    const IK::Triangle_3& T = impl_->tris[t];
    bool neighbour = false;
    for (std::size_t e : exclude) {
      if (e >= impl_->tris.size()) continue;
      const IK::Triangle_3& E = impl_->tris[e];
      if (!E.is_degenerate() && CGAL::orientation(E[0], E[1], E[2], T[0]) == CGAL::COPLANAR &&
          CGAL::orientation(E[0], E[1], E[2], T[1]) == CGAL::COPLANAR &&
          CGAL::orientation(E[0], E[1], E[2], T[2]) == CGAL::COPLANAR) {
        neighbour = true;
        break;
      }
    }
    if (!neighbour) return false;
  }
  return true;
}

bool ExactReference::in_plane_of(std::size_t t, const Vec3& p) const {
  const IK::Triangle_3& T = impl_->tris.at(t);
  return !T.is_degenerate() && CGAL::orientation(T[0], T[1], T[2], IK::Point_3(p[0], p[1], p[2])) == CGAL::COPLANAR;
}

bool ExactReference::coplanar(std::size_t s, std::size_t t) const {
  const IK::Triangle_3 &S = impl_->tris.at(s), &T = impl_->tris.at(t);
  if (S.is_degenerate() || T.is_degenerate()) return false;
  for (int i = 0; i < 3; ++i)
    if (CGAL::orientation(T[0], T[1], T[2], S[i]) != CGAL::COPLANAR) return false;
  return true;
}

std::vector<std::size_t> ExactReference::triangles_containing(const Vec3& x) const {
  IK::Point_3 p(x[0], x[1], x[2]);
  std::vector<Primitive::Id> ids;
  impl_->tree.all_intersected_primitives(CGAL::Bbox_3(x[0], x[1], x[2], x[0], x[1], x[2]), std::back_inserter(ids));
  std::vector<std::size_t> out;
  for (auto it : ids) {
    std::size_t t = std::size_t(it - impl_->tris.begin());
    const IK::Triangle_3& T = impl_->tris[t];
    if (!T.is_degenerate() && T.has_on(p)) out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

SqrtSum ExactReference::tangent_factor(const KernelBox& k, const Vec3& xd, std::size_t t) const {
  PlaneFrame<Q> f;
  QTri tr = impl_->qtri(t);
  SqrtSum zero;
  if (!f.init(tr)) return zero;
  const ExactBox box(k, xd);
  const Q3 &lo = box.lo, &hi = box.hi;
  // The plane's part inside the box projects into the box's rectangle on axes i, j.
  QRing ring = f.clip_to_box({{lo[f.i], lo[f.j]}, {hi[f.i], lo[f.j]}, {hi[f.i], hi[f.j]}, {lo[f.i], hi[f.j]}}, lo, hi);
  if (ring.size() < 3) return zero;
  ring = simplify_ring(ring);
  if (ring.empty()) return zero;
  Domain d;
  impl_->integrate(std::make_shared<const PieceFrame>(f), {ring}, box.pieces, t, false, d);
  return d.factor;
}

ExactQueryResult ExactReference::query(const KernelBox& k, const Vec3& xd, const std::optional<Vec3>& yd,
                                       const std::vector<Vec3>& ancestors, const std::vector<PhotonProbe>& photons,
                                       const ExactOptions& opt) const {
  auto t0 = std::chrono::steady_clock::now();
  ExactQueryResult res;
  const ExactBox box(k, xd);
  const Q3 &lo = box.lo, &hi = box.hi;
  std::vector<Receiver> rs = impl_->receivers(lo, hi);
  WorkCounters work;
  for (auto& r : rs) {
    r.filters = opt.filters;
    r.work = &work;
  }
  tbb::parallel_for(std::size_t(0), rs.size(), [&](std::size_t i) {
    Receiver& r = rs[i];
    impl_->integrate(r.plane, {r.ring}, box.pieces, r.t, opt.keep_pieces, r.whole, opt.filters);
  });
  for (const auto& r : rs) append(res.full, r.whole);

  if (!yd) {
    res.skipped.push_back("observer: no observer given");
  } else {
    const Vec3 y = *yd;
    // Receivers are independent: their shadows and visible parts are computed in parallel (CGAL's
    // lazy exact numbers are thread-safe in 5.5), each into its own domain, and gathered in
    // receiver order, so that the result does not depend on the number of threads.
    const std::size_t nr = rs.size();
    std::vector<ShadowSet> sy(nr);
    std::vector<Domain> dy(nr), dh(opt.hidden ? nr : 0);
    std::vector<VisibleRegion> vr(ancestors.empty() || !opt.ancestors ? 0 : nr);  // D(y, x) on each, for the ancestors
    // Receivers in fixed blocks of consecutive scene order (neighbours, mostly), each block in
    // turn: what hid one is tried first on the next. The blocks do not depend on the thread count.
    // A block's passes from one viewpoint share their candidates (block_candidates), found by one
    // traversal when the first pass of the block asks for them.
    struct Block {
      std::size_t begin, end;
      const Vec3& v;
      std::vector<std::size_t> carry;
      std::optional<std::vector<std::size_t>> pool;
    };
    auto blocks = [&](const Vec3& v, auto&& body) {
      tbb::parallel_for(std::size_t(0), (nr + kCarryBlock - 1) / kCarryBlock, [&](std::size_t b) {
        Block blk{b * kCarryBlock, std::min(nr, (b + 1) * kCarryBlock), v, {}, {}};
        for (std::size_t i = blk.begin; i < blk.end; ++i) body(i, blk);
      });
    };
    auto pass = [&](std::size_t i, Block& blk, const std::vector<IV2>* within = nullptr) {
      // A block of one receiver (a query with one) shares nothing: the pass's own traversal, pruned
      // by its own pyramid, is cheaper than the block's followed by the pass's filter.
      if (blk.end - blk.begin == 1) return impl_->shadows(rs[i], blk.v, nullptr, &blk.carry, nullptr, within);
      if (!blk.pool) blk.pool = impl_->block_candidates(rs, blk.begin, blk.end, blk.v);
      return impl_->shadows(rs[i], blk.v, nullptr, &blk.carry, &*blk.pool, within);
    };
    blocks(y, [&](std::size_t i, Block& blk) {
      sy[i] = pass(i, blk);
      impl_->split_receiver(rs[i], {&sy[i]}, box.pieces, opt.keep_pieces, &dy[i], opt.hidden ? &dh[i] : nullptr, nullptr,
                            vr.empty() ? nullptr : &vr[i]);
    });
    auto gather = [](const std::vector<Domain>& parts, Domain& d) {
      for (const auto& p : parts) append(d, p);
    };
    res.observer.emplace();
    gather(dy, *res.observer);
    if (opt.hidden) {
      res.hidden.emplace();
      gather(dh, *res.hidden);
    }
    const bool any_y = std::any_of(sy.begin(), sy.end(), [](const ShadowSet& s) { return s.any; });
    if (!any_y) res.skipped.push_back("observer_visibility: no occluder meets the pyramid of any receiver");
    if (ancestors.empty()) res.skipped.push_back("ancestors: none given");
    else if (!opt.ancestors) res.skipped.push_back("ancestors: not asked for");
    else {
      for (std::size_t j = 0; j < ancestors.size(); ++j) {
        const Vec3& a = ancestors[j];
        // V(y, x, a) on each receiver: what neither y's nor a's shadows cover.
        std::vector<Domain> da(nr);
        std::vector<char> shadowed(nr, 0);
        std::vector<std::vector<std::size_t>> dropped(nr);
        blocks(a, [&](std::size_t i, Block& blk) {
          if (sy[i].hides_all || dy[i].area.is_zero()) return;  // y sees nothing of it
          // Only a's shadows on what y sees count: those that miss its box are left out.
          const std::vector<IV2> within = vr[i].valid ? box_around(vr[i]) : std::vector<IV2>{};
          ShadowSet sa = pass(i, blk, within.empty() ? nullptr : &within);
          shadowed[i] = sa.any;
          dropped[i] = std::move(sa.dropped);
          if (sa.hides_all) return;
          if (sa.no_edges()) da[i] = dy[i];  // a sees all of it: V(y, x, a) is D(y, x) there
          else if (vr[i].valid)  // a's shadows on y's visible region (its boundary, not y's shadows)
            impl_->split_receiver(rs[i], {&sa}, box.pieces, opt.keep_pieces, &da[i], nullptr, &vr[i]);
          else  // y sees all of the receiver
            impl_->split_receiver(rs[i], {&sa}, box.pieces, opt.keep_pieces, &da[i], nullptr);
        });
        Domain d;
        gather(da, d);
        // Whether a casts on some receiver's cover at all (the note below): the candidates left
        // out unprojected are decided now, exactly, only when nothing else did cast.
        bool cast = std::find(shadowed.begin(), shadowed.end(), 1) != shadowed.end();
        for (std::size_t i = 0; i < nr && !cast; ++i)
          if (!dropped[i].empty()) cast = impl_->shadows(rs[i], a, &dropped[i]).any;
        if (!cast)
          res.skipped.push_back("ancestor_visibility[" + std::to_string(j) + "]: no occluder meets the pyramid of any receiver");
        res.ancestors.push_back(std::move(d));
      }
    }
    for (const auto& ph : photons)
      res.photons.push_back({visible(*yd, ph.p), visible(ph.ancestor, xd)});
  }
  res.stats = {rs.size(), work.passes, work.candidates, work.shadows, work.arrangements, work.curves, work.edges};
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace vkd
