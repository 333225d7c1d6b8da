#include "fast/shadow_regions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fast/triangle_bvh.h"
#include "vkd/closed_form_fast.h"
#include "vkd/piece_finish.h"
#include "vkd/split_visibility.h"

namespace vkd::fast {

namespace {

double ring_area(const std::vector<Vec3>& r) {
  Vec3 s{0, 0, 0};
  for (std::size_t e = 1; e + 1 < r.size(); ++e) s = s + cross(r[e] - r[0], r[e + 1] - r[0]);
  return 0.5 * std::sqrt(dot(s, s));
}

// The receiver R seen from v (local coordinates): its plane (unit normal n towards v, offset),
// v's distance dv > 0 to it, the pyramid's side planes through v (inward normals) and the
// bounding box of conv(v, R).
struct Pyramid {
  Vec3 n{0, 0, 0}, p0{0, 0, 0}, v{0, 0, 0}, lo{0, 0, 0}, hi{0, 0, 0};
  double dv = 0, p0_norm = 0;  // p0_norm = |p0|
  std::vector<Vec3> side;
  double coplanar_tol = 0;  // ShadowOptions::coplanar_tol
};

// R's plane normal N (any length) and v in local coordinates; false when v lies on R's plane.
bool make_pyramid(const ClippedPiece& R, const Vec3& N, const Vec3& v, Pyramid& P) {
  P.v = v;
  P.p0 = R.ring3[0];
  P.p0_norm = std::sqrt(dot(P.p0, P.p0));
  P.n = (1.0 / std::sqrt(dot(N, N))) * N;
  P.dv = dot(P.n, v - P.p0);
  if (P.dv < 0) P.n = -1.0 * P.n, P.dv = -P.dv;
  if (!(P.dv > 0)) return false;
  Vec3 c{0, 0, 0};
  P.lo = P.hi = v;
  for (const auto& q : R.ring3) {
    c = c + (1.0 / double(R.ring3.size())) * q;
    for (int m = 0; m < 3; ++m) P.lo[m] = std::min(P.lo[m], q[m]), P.hi[m] = std::max(P.hi[m], q[m]);
  }
  P.side.clear();
  for (std::size_t e = 0; e < R.ring3.size(); ++e) {
    Vec3 m = cross(R.ring3[e] - v, R.ring3[(e + 1) % R.ring3.size()] - v);
    if (dot(m, m) == 0) continue;
    if (dot(m, c - v) < 0) m = -1.0 * m;
    P.side.push_back(m);
  }
  return true;
}

enum class Shadow { None, Polygon, Whole };

// A candidate occluder in local coordinates, with what does not depend on the piece: its
// vertices' norms and whether v lies in its plane (it then never blocks).
struct Occluder {
  Triangle T;
  double norm[3];
  double lo[3], hi[3];  // T's bounding box
  bool v_in_plane;
};

// The shadow of the occluder O (local coordinates) on R seen from P.v, into `poly`.
Shadow shadow_of(const Occluder& O, const Pyramid& P, std::vector<Vec3>& poly, std::vector<Vec3>& tmp) {
  const Triangle& T = O.T;
  for (int m = 0; m < 3; ++m)
    if (O.hi[m] < P.lo[m] || O.lo[m] > P.hi[m]) return Shadow::None;
  if (O.v_in_plane) return Shadow::None;
  double dmax = -HUGE_VAL;
  for (const auto& q : T) dmax = std::max(dmax, dot(P.n, q - P.p0));
  if (!(dmax > 0)) return Shadow::None;  // on or behind the receiver's plane
  if (P.coplanar_tol > 0) {  // in the receiver's plane within rounding: coplanar, never blocks
    bool on = true;
    for (int m = 0; m < 3; ++m)
      on = on && std::fabs(dot(P.n, T[m] - P.p0)) <= P.coplanar_tol * (O.norm[m] + P.p0_norm);
    if (on) return Shadow::None;
  }
  for (const auto& m : P.side) {
    bool out = true;
    for (const auto& q : T) out = out && dot(m, q - P.v) < 0;
    if (out) return Shadow::None;
  }
  poly.assign(T.begin(), T.end());
  clip_half_space(poly, tmp, [&](const Vec3& q) { return dot(P.n, q - P.p0); });
  for (const auto& m : P.side) {
    if (poly.size() < 3) return Shadow::None;
    clip_half_space(poly, tmp, [&](const Vec3& q) { return dot(m, q - P.v); });
  }
  if (poly.size() < 3) return Shadow::None;
  for (auto& q : poly) {
    const double gap = P.dv - dot(P.n, q - P.p0);  // q's distance below v's level
    if (!(gap > 1e-9 * P.dv)) return Shadow::Whole;
    q = P.v + (P.dv / gap) * (q - P.v);
  }
  return ring_area(poly) > 0 ? Shadow::Polygon : Shadow::None;
}

// Consecutive candidates in groups of kGroup with their joint bounding box (local coordinates).
constexpr std::size_t kGroup = 8;
struct OccluderGroup {
  double lo[3], hi[3];
};

// Whether every occluder of group g certainly gets Shadow::None from shadow_of (the same answer,
// found once for the group): the group's box misses the pyramid's box, or lies certainly behind
// the receiver's plane or outside one side plane. "Certainly": the bound of the linear function
// over the box, computed in double, plus twice an error bound that covers both its own rounding
// and that of shadow_of's per-vertex value (8u sum |n_m| (|c_m| + |o_m|) each, with |c_m| at most
// the box's largest |coordinate|), is negative, so every vertex's rounded value is negative too.
bool group_misses(const OccluderGroup& g, const Pyramid& P) {
  for (int m = 0; m < 3; ++m)
    if (g.hi[m] < P.lo[m] || g.lo[m] > P.hi[m]) return true;
  auto certainly_negative = [&](const Vec3& n, const Vec3& o) {  // max over the box of n . (q - o) < 0
    double sum = 0, mag = 0;
    for (int m = 0; m < 3; ++m) {
      sum += n[m] * ((n[m] >= 0 ? g.hi[m] : g.lo[m]) - o[m]);
      mag += std::fabs(n[m]) * (std::max(std::fabs(g.lo[m]), std::fabs(g.hi[m])) + std::fabs(o[m]));
    }
    return sum + 32 * 0x1p-53 * mag + 1e-300 < 0;
  };
  if (certainly_negative(P.n, P.p0)) return true;  // dmax <= 0: on or behind the plane
  for (const auto& m : P.side)
    if (certainly_negative(m, P.v)) return true;  // every vertex outside this side plane
  return false;
}

// The candidates (ascending scene indices) of view `view` for the pieces [b, e): with the BVH,
// the triangles in conv(view, the pieces' box) (each pyramid of those pieces lies in it); without,
// Embree's box query around conv(view, B(x)), at most `limit` (mc-cv's budget).
std::vector<std::size_t> candidates(const FastScene& s, const std::vector<ClippedPiece>& pieces, std::size_t b,
                                    std::size_t e, const KernelBox& k, const Vec3& x, const Vec3& view,
                                    std::size_t limit, const ShadowOptions& opt) {
  Vec3 lo = x - k.h, hi = x + k.h;
  if (opt.bvh) {
    lo = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (std::size_t i = b; i < e; ++i)
      for (const Vec3& q : pieces[i].ring3)
        for (int m = 0; m < 3; ++m) lo[m] = std::min(lo[m], q[m] + x[m]), hi[m] = std::max(hi[m], q[m] + x[m]);
    if (!(lo[0] <= hi[0])) return {};
    for (int m = 0; m < 3; ++m) {  // the local -> scene rounding, and then some
      const double pad = 1e-12 * (std::fabs(x[m]) + (hi[m] - lo[m]) + 1);
      lo[m] -= pad, hi[m] += pad;
    }
  }
  Vec3 blo = lo, bhi = hi;  // the bounding box of conv(view, box)
  for (int m = 0; m < 3; ++m) blo[m] = std::min(blo[m], view[m]), bhi[m] = std::max(bhi[m], view[m]);
  if (opt.bvh) {
    std::vector<HalfSpace> hull = view_hull(view, lo, hi);
    // A block of one piece: its own pyramid too (the very planes of shadow_of, in scene
    // coordinates), which is often far tighter than the hull over its box (a thin piece, a far
    // view: 8,980 candidates against 715 shadows on a Sponza floor query). in_polytope leaves out
    // a box only when it is outside a plane by 1e-9 of its magnitude, far beyond the rounding of
    // shadow_of's per-vertex tests in local coordinates, which would reject each of its
    // triangles: the same shadows.
    Pyramid P;
    auto normal = [&](const Triangle& RT) { return cross(RT[1] - RT[0], RT[2] - RT[0]); };
    if (opt.prune && e - b == 1 && make_pyramid(pieces[b], normal(s.triangles[pieces[b].triangle]), view - x, P)) {
      hull.push_back({P.n, -dot(P.n, P.p0 + x)});  // on v's side of the piece's plane
      for (const Vec3& m : P.side) hull.push_back({m, -dot(m, view)});
    }
    return opt.bvh->in_polytope(hull, blo, bhi);
  }
  return s.rays.box_candidates(blo, bhi, limit);
}

// The shadows cast from view w on every piece, into `per`. With the BVH, the pieces go in blocks
// of kBlock (their order), each block with its own candidates; without, all with one candidate
// list, of which more than `limit` make every piece not seen edge-on whole (mc-cv's budget).
void cast_on_pieces(const FastScene& s, const std::vector<ClippedPiece>& pieces, const KernelBox& k, const Vec3& x,
                    const std::vector<Vec3>& views, std::size_t w, std::size_t limit, const ShadowOptions& opt,
                    const std::vector<char>& skip, std::vector<PieceShadows>& per) {
  constexpr std::size_t kBlock = 64;
  const Vec3& view = views[w];
  const Vec3 v = view - x;
  std::vector<std::size_t> cand;
  std::vector<Occluder> local;
  std::vector<OccluderGroup> groups;
  auto load = [&](std::size_t b, std::size_t e) {
    cand = candidates(s, pieces, b, e, k, x, view, limit, opt);
    local.clear();
    if (cand.size() <= limit)
      for (std::size_t t : cand) {
        const Triangle& T = s.triangles[t];
        Occluder& O = local.emplace_back();
        O.T = {T[0] - x, T[1] - x, T[2] - x};
        for (int m = 0; m < 3; ++m) {
          O.norm[m] = std::sqrt(dot(O.T[m], O.T[m]));
          O.lo[m] = std::min({O.T[0][m], O.T[1][m], O.T[2][m]}), O.hi[m] = std::max({O.T[0][m], O.T[1][m], O.T[2][m]});
        }
        O.v_in_plane = dot(cross(O.T[1] - O.T[0], O.T[2] - O.T[0]), v - O.T[0]) == 0;
      }
    groups.clear();
    for (std::size_t g = 0; g < local.size(); g += kGroup) {
      OccluderGroup& G = groups.emplace_back();
      for (int m = 0; m < 3; ++m) G.lo[m] = HUGE_VAL, G.hi[m] = -HUGE_VAL;
      for (std::size_t c = g; c < std::min(local.size(), g + kGroup); ++c)
        for (int m = 0; m < 3; ++m) G.lo[m] = std::min(G.lo[m], local[c].lo[m]), G.hi[m] = std::max(G.hi[m], local[c].hi[m]);
    }
  };
  if (!opt.bvh) load(0, pieces.size());
  std::vector<Vec3> poly, tmp;
  Pyramid P;
  P.coplanar_tol = opt.coplanar_tol;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (opt.bvh && i % kBlock == 0) load(i, std::min(pieces.size(), i + kBlock));
    if (per[i].whole || (!skip.empty() && skip[i])) continue;
    const Triangle& RT = s.triangles[pieces[i].triangle];
    const Vec3 N = cross(RT[1] - RT[0], RT[2] - RT[0]);
    // Seen edge-on (the integrand's test, on the scene coordinates): nothing visible from v,
    // nor, for an ancestor, from the observer.
    if (plane_contains(RT, views[0]) || plane_contains(RT, view) || !make_pyramid(pieces[i], N, v, P)) continue;
    if (opt.degenerate_unshadowed && P.side.size() < 3) continue;
    if (cand.size() > limit) {
      per[i].whole = true;
      continue;
    }
    for (std::size_t c = 0; c < cand.size() && !per[i].whole; ++c) {
      if (opt.prune && c % kGroup == 0 && group_misses(groups[c / kGroup], P)) {  // none of the group casts
        c += kGroup - 1;
        continue;
      }
      if (cand[c] == pieces[i].triangle) continue;
      const Shadow sh = shadow_of(local[c], P, poly, tmp);
      if (sh == Shadow::Whole || (sh == Shadow::Polygon && per[i].rings.size() >= opt.max_per_piece)) {
        per[i].whole = true;
      } else if (sh == Shadow::Polygon) {
        per[i].rings.push_back(poly);
        per[i].view.push_back(std::uint32_t(w));
      }
    }
  }
}

}  // namespace

void add_view_shadows(const FastScene& s, const std::vector<ClippedPiece>& pieces, const KernelBox& k, const Vec3& x,
                      const std::vector<Vec3>& views, std::size_t w, const std::vector<char>& skip, const ShadowOptions& opt,
                      std::vector<PieceShadows>& per) {
  const std::size_t limit = opt.bvh ? std::numeric_limits<std::size_t>::max()  // no budget
                                    : std::min(opt.budget, opt.max_pairs / std::max<std::size_t>(1, pieces.size()));
  cast_on_pieces(s, pieces, k, x, views, w, limit, opt, skip, per);
}

std::vector<PieceShadows> piece_shadows(const FastScene& s, const std::vector<ClippedPiece>& pieces, const KernelBox& k,
                                        const Vec3& x, const std::vector<Vec3>& views, const ShadowOptions& opt) {
  std::vector<PieceShadows> per(pieces.size());
  for (std::size_t w = 0; w < views.size(); ++w) add_view_shadows(s, pieces, k, x, views, w, {}, opt, per);
  drop_whole_rings(per);
  return per;
}

void drop_whole_rings(std::vector<PieceShadows>& per) {
  for (auto& p : per)
    if (p.whole) p.rings.clear(), p.view.clear();
}

namespace {
struct Box2 {
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
};
Box2 bounds(const std::vector<Pt2<double>>& r) {
  Box2 b;
  for (const auto& p : r)
    for (int m = 0; m < 2; ++m) b.lo[m] = std::min(b.lo[m], p[m]), b.hi[m] = std::max(b.hi[m], p[m]);
  return b;
}
bool apart(const Box2& a, const Box2& b) {
  return a.hi[0] < b.lo[0] || b.hi[0] < a.lo[0] || a.hi[1] < b.lo[1] || b.hi[1] < a.lo[1];
}
// Removes the vertices of a convex ring that lie within 1e-12 of its extent from the previous kept
// one: two projections of one point, or a clip point next to a vertex, differ by rounding, and
// the line through them has an arbitrary direction. As a splitting polygon (split_convex) such an
// edge would cut away a part of what it holds.
void drop_short_edges(std::vector<Pt2<double>>& r) {
  if (r.size() < 2) return;
  const Box2 b = bounds(r);
  const double ext = std::max(b.hi[0] - b.lo[0], b.hi[1] - b.lo[1]), tol = 1e-12 * ext;
  std::vector<Pt2<double>> out;
  for (const auto& p : r)
    if (out.empty() || std::fabs(p[0] - out.back()[0]) > tol || std::fabs(p[1] - out.back()[1]) > tol) out.push_back(p);
  while (out.size() > 1 && std::fabs(out[0][0] - out.back()[0]) <= tol && std::fabs(out[0][1] - out.back()[1]) <= tol)
    out.pop_back();
  r.swap(out);
}
}  // namespace

double extent(const std::vector<Pt2<double>>& r) {
  const Box2 b = bounds(r);
  return std::max(b.hi[0] - b.lo[0], b.hi[1] - b.lo[1]);
}

bool is_sliver(const std::vector<Pt2<double>>& ring, double piece_area2, double piece_extent) {
  const double a2 = ring_area2(ring);
  return a2 < 1e-13 * piece_area2 || a2 < 1e-10 * piece_extent * extent(ring);
}

bool shadow_overlay(const ClippedPiece& piece, const PieceShadows& sh, std::vector<ShadowFragment>& out,
                    std::size_t budget, std::size_t max_splits, bool stop_at_view0, std::size_t first, bool* all_closed) {
  std::size_t splits = 0;
  if (first == 0) out.assign(1, ShadowFragment{piece.ring, {}});
  std::vector<Box2> box;
  std::vector<std::vector<Pt2<double>>> outside;
  // With stop_at_view0: fragments hidden from view 0 or slivers (closed: never split again).
  const double piece_area2 = ring_area2(piece.ring), piece_extent = extent(piece.ring);
  auto sliver = [&](const std::vector<Pt2<double>>& r) { return stop_at_view0 && is_sliver(r, piece_area2, piece_extent); };
  std::vector<char> closed;
  std::size_t open = 0;
  for (const ShadowFragment& f : out) {
    box.push_back(bounds(f.ring));
    closed.push_back(stop_at_view0 && ((!f.views.empty() && f.views[0] == 0) || sliver(f.ring)));
    open += !closed.back();
  }
  for (std::size_t r = first; r < sh.rings.size(); ++r) {
    if (stop_at_view0 && open == 0) break;  // every fragment is closed: nothing changes
    std::vector<Pt2<double>> S;
    for (const auto& q : sh.rings[r]) S.push_back(piece.frame.project(q));
    S = convex_hull(std::move(S));  // rounded projections of a convex polygon may not be convex
    drop_short_edges(S);
    if (S.size() < 3) continue;
    // Within the piece: exact shadows are, rounded ones (thin pieces' side planes) may not be.
    S = clip_convex(S, piece.ring);
    drop_short_edges(S);
    if (S.size() < 3 || !(ring_area2(S) > 0)) continue;
    const Box2 bs = bounds(S);
    const std::uint32_t w = sh.view[r];
    // Each fragment that S overlaps (and that does not have w yet) is split along S's edges: its
    // part inside S gains the view w in place, its parts outside keep its label and go to the end
    // (S misses them). With stop_at_view0, a closed fragment is not split further.
    const std::size_t n0 = out.size();
    for (std::size_t i = 0; i < n0; ++i) {
      const std::vector<std::uint32_t>& fv = out[i].views;
      if (apart(box[i], bs) || closed[i] || std::binary_search(fv.begin(), fv.end(), w)) continue;
      if (++splits > max_splits) return false;
      outside.clear();
      std::vector<Pt2<double>> inside = split_convex(out[i].ring, S, outside);
      if (inside.size() < 3 || !(ring_area2(inside) > 0)) continue;
      if (out.size() + outside.size() > budget) return false;
      std::vector<std::uint32_t> v = out[i].views;
      --open;  // i was open; its parts are open unless closed
      for (auto& o : outside) {
        const bool c = sliver(o);
        open += !c;
        box.push_back(bounds(o));
        closed.push_back(c);
        out.push_back({std::move(o), v});
      }
      v.insert(std::upper_bound(v.begin(), v.end(), w), w);
      const bool c = stop_at_view0 && (w == 0 || sliver(inside));
      open += !c;
      closed[i] = c;
      box[i] = bounds(inside);
      out[i] = {std::move(inside), std::move(v)};
    }
  }
  if (all_closed) *all_closed = stop_at_view0 && open == 0;
  return true;
}

PieceValues<double> fragment_closed_form(const ClippedPiece& P, const std::vector<Pt2<double>>& ring, const KernelBox& k) {
  PieceValues<double> out{0, 0};
  const Vec3 origin{0, 0, 0}, a = P.frame.lift(ring[0]);
  for (std::size_t e = 1; e + 1 < ring.size(); ++e) {
    const Triangle t{a, P.frame.lift(ring[e]), P.frame.lift(ring[e + 1])};
    double f = 0, ar = 0;
    const FastPiece r = fast_closed_form_piece(t, k, origin, f, ar);
    if (r == FastPiece::Undecided) {
      RingIntegral<double> ri;
      auto to_u = [&](const Pt2<double>& p) {
        const auto L = P.frame.lift(p);
        return std::array<double, 3>{L[0] / k.h[0], L[1] / k.h[1], L[2] / k.h[2]};
      };
      add_ring(ri, {ring[0], ring[e], ring[e + 1]}, ring[0], to_u);
      const PieceValues<double> v = finish_piece(ri, area_element(P.frame));
      f = v.factor, ar = v.area;
    }
    out.factor += f;
    out.area += ar;
  }
  return out;
}

}  // namespace vkd::fast
