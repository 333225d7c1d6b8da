// receiver_shadows.cpp: a pass, what one viewpoint casts on one receiver: the candidates (the
// block's pool or a traversal of the scene's tree), the certified filters that skip candidates
// whose shadows certainly miss what matters, the double guide and its exact check, and the
// projected shadows (lazy exact points, see exact_engine.h for the engine's other steps).
#include "vkd/exact_engine.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "vkd/cover_check.h"  // the exact check of the guide's proposal
#include "vkd/line_plane.h"
#include "vkd/recipe_point.h"

namespace vkd {

namespace {

// The most occluders a block carries: the covers that the guide finds join what is carried
// (fewer passes of a block's hidden receivers reach the guide) until they would exceed this.
constexpr std::size_t kCarryMax = 12;

}  // namespace

std::optional<bool> ExactReference::Impl::hidden_by(const Receiver& r, const Vec3& v,
                                                    const std::vector<std::size_t>& few) const {
  if (r.work) {
    ++r.work->passes;
    r.work->candidates += few.size();
  }
  CoverCheck check(r.frame(), r.ring, r.ring_points, v);
  for (std::size_t o : few) {
    if (check.empty()) return true;  // nothing left: the rest hide nothing more (and cannot give up)
    if (o != r.t && !check.subtract(scene.triangles[o])) return std::nullopt;
  }
  return check.empty();
}

CandidatePool ExactReference::Impl::block_candidates(const std::vector<Receiver>& rs, std::size_t b, std::size_t e,
                                                    const Vec3& vd, const CandidatePool* from) const {
  double lo[3], hi[3];
  for (int m = 0; m < 3; ++m) lo[m] = HUGE_VAL, hi[m] = -HUGE_VAL;
  for (std::size_t i = b; i < e; ++i)
    for (int m = 0; m < 3; ++m) lo[m] = std::min(lo[m], rs[i].cover_lo[m]), hi[m] = std::max(hi[m], rs[i].cover_hi[m]);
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
  const CGAL::Bbox_3 region(std::min(lo[0], vd[0]), std::min(lo[1], vd[1]), std::min(lo[2], vd[2]), std::max(hi[0], vd[0]),
                            std::max(hi[1], vd[1]), std::max(hi[2], vd[2]));
  if (from) {  // the traversal's own test on each triangle of the larger pool, in its order (sorted)
    from->filter(planes, region, boxes, out);
  } else {
    PolytopeTraversal<Primitive, TriIt> trav{planes, region, tris.begin(), out};
    tree.traversal(PolytopeQuery{}, trav);
    std::sort(out.begin(), out.end());
  }
  return CandidatePool(std::move(out), boxes);
}

std::vector<Halfspace> ExactReference::Impl::pyramid_sides(const std::vector<Q3>& P, const std::vector<IVU3>& Pi,
                                                           const IVU3& ci, const Vec3& vd) const {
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
  std::optional<Q3> c;  // the exact centroid, where the intervals do not decide (almost never)
  for (std::size_t e = 0; e < n; ++e) {
    if (centroid_side[e] == 0 && !c) {
      c = Q3{0, 0, 0};
      for (const Q3& p : P)
        for (int m = 0; m < 3; ++m) (*c)[m] += p[m];
      for (int m = 0; m < 3; ++m) (*c)[m] /= Q(long(n));
    }
    if (centroid_side[e] < 0 || (centroid_side[e] == 0 && planes[e].eval(*c) < 0)) planes[e].flip();
  }
  return planes;
}

CGAL::Bbox_3 ExactReference::Impl::pyramid_box(const std::vector<Q3>& P, const Q3& v) {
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

CGAL::Bbox_3 ExactReference::Impl::pyramid_box(const Receiver& r, const Q3& v) {
  double lo[3], hi[3];
  for (int m = 0; m < 3; ++m) lo[m] = std::min(down(v[m]), r.cover_lo[m]), hi[m] = std::max(up(v[m]), r.cover_hi[m]);
  return CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
}

void ExactReference::Impl::drop_outside_within(const Receiver& r, const Vec3& vd, const Halfspace& base,
                                               const std::vector<IV2>& within, std::vector<std::size_t>& cands,
                                               std::vector<std::size_t>& dropped) const {
  // W's corners (the intervals' lower ends suffice: W's vertices are single doubles) in 3-D.
  std::vector<Q3> w3;
  std::vector<IVU3> w3i;
  for (const IV2& p : within) {
    const Q3 P = r.frame().lift(QP2{Q(p[0].inf()), Q(p[1].inf())});
    w3.push_back(P);
    w3i.push_back({ivu(P[0]), ivu(P[1]), ivu(P[2])});
  }
  const std::vector<Halfspace> planes = pyramid_sides(w3, w3i, centroid_iv(w3i), vd);
  std::vector<const Halfspace*> all{&base};
  for (const auto& h : planes) all.push_back(&h);
  const CGAL::Bbox_3 region = pyramid_box(w3, q3(vd));
  std::size_t k = 0;
  for (std::size_t o : cands) {
    if (box_may_meet(all, region, boxes[o])) cands[k++] = o;
    else dropped.push_back(o);
  }
  cands.resize(k);
}

ShadowSet ExactReference::Impl::shadows(const Receiver& r, const Vec3& vd, const std::vector<std::size_t>* only,
                                        std::vector<std::size_t>* carry, const CandidatePool* pool,
                                        const std::vector<IV2>* within) const {
  ShadowSet out;
  const Q3 v = q3(vd);
  const IK::Point_3 vk(vd[0], vd[1], vd[2]);
  const IK::Triangle_3& RT = tris[r.t];
  const CGAL::Orientation vside = CGAL::orientation(RT[0], RT[1], RT[2], vk);
  // v's side of the receiver plane, s(v) = N . (v - A) with N = (t1 - t0) x (t2 - t0) and A = t0
  // (exact_frame): the sign of det(t1 - t0, t2 - t0, v - t0), CGAL's exact orientation of v.
  if (vside == CGAL::COPLANAR) {  // the viewpoint is in the receiver's plane: seen edge-on, nothing visible
    out.hides_all = true;
    return out;
  }
  const int sside = int(vside);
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
  const std::vector<Halfspace> planes = pyramid_sides(r.cover3, r.cover3_iv, r.cover_centroid_iv, vd);
  const Halfspace& base = r.base[sside > 0 ? 0 : 1];
  // Conservative candidates: triangles whose boxes meet the pyramid's bounding box.
  const CGAL::Bbox_3 region = pyramid_box(r, v);
  std::vector<const Halfspace*> all_planes;  // pruning by the certified box bound (a filter)
  if (r.filters) {
    all_planes.push_back(&base);
    for (const auto& h : planes) all_planes.push_back(&h);
  }
  std::vector<std::size_t> cands;
  if (only) {
    cands = *only;
  } else if (pool && r.filters) {
    pool->filter(all_planes, region, boxes, cands);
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
    // A vertex of the receiver's is in its plane: said without the predicate, whose filters cannot
    // show a determinant with two equal rows zero and fall back to exact arithmetic (a neighbour
    // of the receiver shares one or two of its vertices).
    for (int k = 0; k < 3; ++k)
      os[k] = OT[k] == RT[0] || OT[k] == RT[1] || OT[k] == RT[2] ? CGAL::COPLANAR : CGAL::orientation(RT[0], RT[1], RT[2], OT[k]);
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
    // by the pyramid, the clip leaves nothing: the occluder meets the closed pyramid over the
    // cover (on v's side of the plane) in no area, so what it hides within the cover has none
    // (the region below would have no area, and an occluder that is in fact below would project
    // to a shadow without area on the cover).
    if (r.filters && !certain_below) {
      CGAL::Protect_FPU_rounding<true> upward;
      if (clip3_certainly_empty(od, all_planes)) continue;  // all_planes: base, then the sides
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
  // arithmetic on the doubles) when some predicate asks for it; the integration takes the same
  // point's double-double enclosure from the doubles (LinePlane::meet_dd), no rational.
  const auto plane_q = std::make_shared<const LinePlane>(r.frame().N, r.frame().A, fi, fj);
  auto on_plane = [&](const Vec3& a, const Vec3& b) {
    {
      CGAL::Protect_FPU_rounding<true> upward;
      const IVU sa = side_of_plane.eval_up(a), sb = side_of_plane.eval_up(b), den = sa - sb;
      if (den.inf() > 0 || den.sup() < 0)
        return recipe_point((IVU(b[fi]) * sa - IVU(a[fi]) * sb) / den, (IVU(b[fj]) * sa - IVU(a[fj]) * sb) / den,
                            [plane_q, a, b] { return plane_q->meet(a, b); },
                            [plane_q, a, b](DDP2& e) { return plane_q->meet_dd(a, b, e); });
    }
    // The intervals do not show the ends at different levels: the rational at once.
    const QP2 e = plane_q->meet(a, b);
    return known_point(e);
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
            id = out.point(known_point(od[k][fi], od[k][fj]), ShadowSet::Key{od[k], od[k]});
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
      // Crosses v's level (a part of it does not project forward from v). What it hides on the
      // receiver's plane is, up to its boundary, the intersection of four half-planes: the traces
      // of the three planes through v and an edge (the side of the third vertex: together, the
      // cone from v over the occluder) and the trace of its plane (the side away from v), wherever
      // the occluder lies (cover_check.h's geometry). That region within the cover, in exact
      // rationals: the cover clipped by the four traces (the same region, hence the same exact
      // vertices, as the projection of the occluder clipped by the pyramid over the cover, and
      // much shorter numbers on the way).
      // Each trace's sign at the region's vertices in interval arithmetic first: all certainly
      // >= 0 keeps the region, all certainly < 0 empties it (what the exact clip gives); the
      // exact coefficients and clip only where the intervals leave a vertex undecided.
      const PlaneFrame<Q>& f = r.frame();
      // The planes of the four (through p, q, r: n = (q - p) x (r - p), d = -n . p; the side of s
      // kept), traced on the receiver's plane (plane_trace).
      struct Plane {
        const Vec3 *p, *q, *r, *s;
      };
      const Plane four[4] = {{&vd, &od[0], &od[1], &od[2]}, {&vd, &od[1], &od[2], &od[0]}, {&vd, &od[2], &od[0], &od[1]},
                             {&od[0], &od[1], &od[2], &vd}};  // the last: its plane, v on the side dropped
      IVU ali, bei, gai;
      {
        CGAL::Protect_FPU_rounding<true> upward;
        ali = ivu(f.alpha), bei = ivu(f.beta), gai = ivu(f.gamma);
      }
      std::vector<QP2> region = r.cover;
      std::vector<std::array<IVU, 2>> region_iv = r.cover_iv;
      for (int k = 0; k < 4 && region.size() >= 3; ++k) {
        const Plane& P = four[k];
        int keep = 0;  // the sign of n . (s - p) for the kept side (v's: its opposite), 2 when undecided
        bool all_in = true, all_out = true;
        {
          CGAL::Protect_FPU_rounding<true> upward;
          const IVU3 p{IVU((*P.p)[0]), IVU((*P.p)[1]), IVU((*P.p)[2])};
          const IVU3 n = cross3(sub3(IVU3{IVU((*P.q)[0]), IVU((*P.q)[1]), IVU((*P.q)[2])}, p),
                                sub3(IVU3{IVU((*P.r)[0]), IVU((*P.r)[1]), IVU((*P.r)[2])}, p));
          const IVU side = dot3(n, sub3(IVU3{IVU((*P.s)[0]), IVU((*P.s)[1]), IVU((*P.s)[2])}, p));
          keep = side.inf() > 0 ? 1 : side.sup() < 0 ? -1 : 2;
          if (keep != 2) {
            if (k == 3) keep = -keep;
            const std::array<IVU, 3> l = plane_trace(n, IVU(-dot3(n, p)), IVU(double(keep)), f.i, f.j, f.k, ali, bei, gai);
            for (const auto& q : region_iv) {
              const IVU val = l[0] * q[0] + l[1] * q[1] + l[2];
              all_in = all_in && val.inf() >= 0;
              all_out = all_out && val.sup() < 0;
            }
          }
        }
        if (keep != 2 && all_in) continue;
        if (keep != 2 && all_out) {
          region.clear();
          break;
        }
        const Q3 p = q3(*P.p), n = cross3(sub3(q3(*P.q), p), sub3(q3(*P.r), p));
        int sign = sgn(dot3(n, sub3(q3(*P.s), p)));
        if (k == 3) sign = -sign;
        region = clip_halfplane(region, plane_trace(n, Q(-dot3(n, p)), Q(sign), f.i, f.j, f.k, f.alpha, f.beta, f.gamma));
        region_iv.clear();
        for (const QP2& q : region) region_iv.push_back({ivu(q[0]), ivu(q[1])});
      }
      if (region.size() < 3) continue;
      // A vertex of the region that is a vertex of the whole triangle's cover (its ring) is that
      // scene vertex: keyed, so that the arrangement takes the ring's own object for it.
      for (const QP2& q : region) {
        std::optional<ShadowSet::Key> key;
        for (std::size_t m = 0; m < r.ring_points.size() && !key; ++m)
          if (q == r.cover[m]) key = ShadowSet::Key{r.ring_points[m], r.ring_points[m]};
        poly.push_back(out.exact_point(q, key));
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
    if (!overlaps) overlaps = r.filters ? overlap_with_area_filtered(sh, cover) : overlap_with_area(sh, cover);
    if (!*overlaps) continue;  // its shadow misses the receiver's cover
    out.any = true;
    if (meets_within == std::optional<bool>(false)) continue;  // it misses all that matters
    // A convex shadow that contains every receiver vertex hides the whole receiver. On the points'
    // intervals first (a vertex certainly outside one edge decides it: no exact orientation of a
    // vertex on another edge's line), exactly where they leave it open.
    bool covers = true, open = !r.filters;
    if (r.filters) {
      CGAL::Protect_FPU_rounding<true> upward;
      for (std::size_t e = 0; e < sh.size() && covers; ++e)
        for (const EP2& p : ring) {
          const IVU o = orient_iv(CGAL::approx(sh[e]), CGAL::approx(sh[(e + 1) % sh.size()]), CGAL::approx(p));
          if (o.sup() < 0) {
            covers = false;
            break;
          }
          open = open || !(o.inf() >= 0);
        }
    }
    for (std::size_t e = 0; e < sh.size() && covers && open; ++e)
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

}  // namespace vkd
