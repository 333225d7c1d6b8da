// exact_receivers.cpp: the receivers of a query (the scene's triangles clipped to the box B(x),
// each in its plane frame with what its passes share) and the integration of their pieces. Exact
// rationals throughout; the intervals and doubles kept beside them are filters and hints (see
// exact_engine.h for the engine's other steps).
#include "vkd/exact_engine.h"
#include "vkd/exact_frame.h"
#include "vkd/labelled_clip.h"

#include <algorithm>
#include <cmath>

namespace vkd {

std::vector<std::size_t> ExactReference::Impl::in_bbox(const CGAL::Bbox_3& b) const {
  std::vector<Primitive::Id> ids;
  tree.all_intersected_primitives(b, std::back_inserter(ids));
  std::vector<std::size_t> out;
  out.reserve(ids.size());
  for (auto it : ids) out.push_back(std::size_t(it - tris.begin()));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Receiver> ExactReference::Impl::receivers(const Q3& lo, const Q3& hi) const {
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
    const Triangle& td = scene.triangles[t];
    PlaneFrame<Q> f;
    thread_local FrameIntegers fint;  // the frame's integers, for the cover's lifts
    if (!exact_frame(td, f, &fint)) continue;  // degenerate triangle: zero area
    QTri tr = qtri(t);
    QRing tri_ring = f.ccw_ring(tr);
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
    QRing ring;
    if (!whole) {
      // PlaneFrame::clip_to_box and simplify_ring with each edge's line carried (LabelledRing):
      // which of the ring's edges lie on the triangle's edges (split_receiver gives those the
      // triangle edge's line, which the neighbours' shadows share).
      LabelledRing lr = clip_triangle_labelled(f, tri_ring, lo, hi, keeps);
      ring = std::move(lr.ring);
      r.ring_lines = std::move(lr.lines);
      r.ring_vertices = std::move(lr.vertices);
    }
    if (!whole && (ring.empty() || ring_area_is_zero(ring))) continue;
    // (!whole: some vertex lies outside the box, so the clipped ring is not the triangle's.)
    GuideReceiver& g = r.guide;
    const bool swapped = f.N[f.k] < 0;  // ccw_ring's order: 0, 2, 1
    if (whole) {  // the lifts of the triangle's own ring are its vertices, in ring order
      r.cover = tri_ring;
      ring = std::move(tri_ring);
      r.cover3.reserve(3);
      r.cover3.push_back(std::move(tr[0]));
      r.cover3.push_back(std::move(swapped ? tr[2] : tr[1]));
      r.cover3.push_back(std::move(swapped ? tr[1] : tr[2]));
      r.ring_points = {td[0], swapped ? td[2] : td[1], swapped ? td[1] : td[2]};
      r.ring_vertices = {0, swapped ? 2 : 1, swapped ? 1 : 2};
      g.ring3 = r.ring_points;
      // The cover's intervals and bounds from its double vertices (what ivu, down and up give on
      // their rationals: the doubles themselves).
      for (const Vec3& P : r.ring_points) {
        r.cover_iv.push_back({IVU(P[std::size_t(f.i)]), IVU(P[std::size_t(f.j)])});
        r.cover3_iv.push_back({IVU(P[0]), IVU(P[1]), IVU(P[2])});
      }
      for (int m = 0; m < 3; ++m) {
        r.cover_lo[m] = std::min({r.ring_points[0][m], r.ring_points[1][m], r.ring_points[2][m]});
        r.cover_hi[m] = std::max({r.ring_points[0][m], r.ring_points[1][m], r.ring_points[2][m]});
      }
    } else {
      Q a0 = std::max(lo[f.i], std::min({tri_ring[0][0], tri_ring[1][0], tri_ring[2][0]}));
      Q a1 = std::min(hi[f.i], std::max({tri_ring[0][0], tri_ring[1][0], tri_ring[2][0]}));
      Q b0 = std::max(lo[f.j], std::min({tri_ring[0][1], tri_ring[1][1], tri_ring[2][1]}));
      Q b1 = std::min(hi[f.j], std::max({tri_ring[0][1], tri_ring[1][1], tri_ring[2][1]}));
      r.cover = {{a0, b0}, {a1, b0}, {a1, b1}, {a0, b1}};
      for (const auto& p : r.cover) r.cover3.push_back(exact_lift(f, fint, p));  // = f.lift(p)
      // The guide's ring in 3-D: lifted in double (a hint, cover_guess.h).
      const double al = f.alpha.get_d(), be = f.beta.get_d(), ga = f.gamma.get_d();
      for (const auto& p : ring) {
        Vec3 q;
        q[f.i] = p[0].get_d(), q[f.j] = p[1].get_d();
        q[f.k] = al * q[f.i] + be * q[f.j] + ga;
        g.ring3.push_back(q);
      }
      for (const auto& p : r.cover) r.cover_iv.push_back({ivu(p[0]), ivu(p[1])});
      for (const Q3& P : r.cover3) r.cover3_iv.push_back({ivu(P[0]), ivu(P[1]), ivu(P[2])});
      for (int m = 0; m < 3; ++m) r.cover_lo[m] = HUGE_VAL, r.cover_hi[m] = -HUGE_VAL;
      for (const Q3& P : r.cover3)
        for (int m = 0; m < 3; ++m) r.cover_lo[m] = std::min(r.cover_lo[m], down(P[m])), r.cover_hi[m] = std::max(r.cover_hi[m], up(P[m]));
    }
    r.ring = std::move(ring);
    r.cover_centroid_iv = centroid_iv(r.cover3_iv);
    g.triangle = t;
    g.i = f.i, g.j = f.j;
    for (int m = 0; m < 3; ++m) g.N[m] = f.N[m].get_d(), g.A[m] = f.A[m].get_d();
    for (const auto& p : r.ring) g.ring.push_back({p[0].get_d(), p[1].get_d()});
    r.plane = std::make_shared<const PieceFrame>(std::move(f));  // last: marks r as kept
    // The plane's half-spaces on the frame's N and A (which live as long as r.plane).
    r.base.reserve(2);
    r.base.push_back(Halfspace::of(r.plane->frame.N, r.plane->frame.A));
    r.base.push_back(r.base[0]);
    r.base[1].flip();
  }
  if (!rs.empty() && !rs.back().plane) rs.pop_back();
  return rs;
}

void ExactReference::Impl::integrate(const std::shared_ptr<const PieceFrame>& plane, const std::vector<QRing>& rings,
                                     const std::shared_ptr<const PieceBox>& box, std::size_t t, bool keep, Domain& d,
                                     bool deferred) const {
  if (rings.empty() || rings[0].empty()) return;
  integrate(std::make_shared<const ExactPieceGeometry>(ExactPieceGeometry{plane, rings, nullptr}), box, t, keep, d, deferred);
}

void ExactReference::Impl::integrate(const std::shared_ptr<const ExactPieceGeometry>& geom, const std::shared_ptr<const PieceBox>& box,
                                     std::size_t t, bool keep, Domain& d, bool deferred) const {
  SqrtSum F, A;
  const PlaneFrame<Q>& f = geom->frame();
  // The closed form (exact_piece.h): the area and the kernel integral as certified enclosures
  // that become exact only where a rounding or a comparison needs them.
  if (deferred) integrate_rings_deferred(geom, box, F, A);
  else integrate_rings(f, geom->exact_rings(), box->x, box->invh, F, A);
  d.factor.add(F);
  d.area.add(A);
  if (keep) {
    DomainPiece piece;
    piece.triangle = t;
    for (const auto& r : geom->exact_rings()) {
      std::vector<Vec3> rr;
      for (const auto& p : r) {
        Q3 P = f.lift(p);
        rr.push_back({round_to_double(P[0]), round_to_double(P[1]), round_to_double(P[2])});
      }
      piece.rings.push_back(std::move(rr));
    }
    piece.area = A;
    piece.kernel_integral = F;
    piece.exact = geom;
    d.pieces.push_back(std::move(piece));
  }
}

}  // namespace vkd
