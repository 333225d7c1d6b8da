// The exact reference. Every predicate is decided on exact rationals (mpq_class) or by CGAL's
// exact predicates on the double inputs; no epsilon appears. Exactness ends only when a SqrtSum is
// rounded for output (see exact_number.h) and when piece vertices are rounded to double for display.
#include "vkd/exact_domains.h"

#include "vkd/cgal_kernel.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "vkd/exact_piece.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

namespace {

using Q = mpq_class;
using Q3 = std::array<Q, 3>;
using QTri = std::array<Q3, 3>;
using QP2 = Pt2<Q>;
using QRing = std::vector<QP2>;

using EK = cgal::ExactKernel;
using IK = cgal::InputKernel;
using Polygon2 = CGAL::Polygon_2<EK>;
using PolygonWH = CGAL::Polygon_with_holes_2<EK>;
using PolySet = CGAL::Polygon_set_2<EK>;

using TriIt = std::vector<IK::Triangle_3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<IK, TriIt>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<IK, Primitive>>;

Q3 q3(const Vec3& v) { return {Q(v[0]), Q(v[1]), Q(v[2])}; }
Q3 sub(const Q3& a, const Q3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Q3 crossq(const Q3& a, const Q3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Q dotq(const Q3& a, const Q3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Conservative double bounds of a rational (outward by one ulp).
double down(const Q& q) { return std::nextafter(q.get_d(), -HUGE_VAL); }
double up(const Q& q) { return std::nextafter(q.get_d(), HUGE_VAL); }

// A linear functional f(q) = n . (q - o) on 3-D points.
struct Halfspace {
  Q3 n, o;
  Q eval(const Q3& q) const { return dotq(n, sub(q, o)); }
};

// Clips a convex 3-D polygon by f >= 0 (Sutherland-Hodgman, exact).
std::vector<Q3> clip3(const std::vector<Q3>& poly, const Halfspace& h) {
  std::vector<Q3> out;
  const std::size_t n = poly.size();
  if (n == 0) return out;
  std::vector<Q> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = h.eval(poly[i]);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t j = (i + 1) % n;
    if (f[i] >= 0) out.push_back(poly[i]);
    if ((f[i] > 0 && f[j] < 0) || (f[i] < 0 && f[j] > 0)) {
      Q t = f[i] / (f[i] - f[j]);
      Q3 p;
      for (int m = 0; m < 3; ++m) p[m] = poly[i][m] + t * (poly[j][m] - poly[i][m]);
      out.push_back(p);
    }
  }
  std::vector<Q3> clean;
  for (auto& p : out)
    if (clean.empty() || clean.back() != p) clean.push_back(p);
  while (clean.size() > 1 && clean.front() == clean.back()) clean.pop_back();
  return clean;
}

// Removes repeated and collinear vertices; returns a ring with >= 3 vertices or an empty one.
QRing simplify_ring(const QRing& in) {
  QRing r;
  for (auto& p : in)
    if (r.empty() || r.back() != p) r.push_back(p);
  while (r.size() > 1 && r.front() == r.back()) r.pop_back();
  bool changed = true;
  while (changed && r.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
      const QP2& a = r[(i + r.size() - 1) % r.size()];
      const QP2& b = r[i];
      const QP2& c = r[(i + 1) % r.size()];
      if (cross2(a, b, c) == 0) {
        r.erase(r.begin() + long(i));
        changed = true;
        break;
      }
    }
  }
  if (r.size() < 3) r.clear();
  return r;
}

Q ring_area2(const QRing& r) {
  Q s = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const QP2& a = r[i];
    const QP2& b = r[(i + 1) % r.size()];
    s += a[0] * b[1] - a[1] * b[0];
  }
  return s;
}

Polygon2 to_cgal(const QRing& r) {
  Polygon2 p;
  for (auto& v : r) p.push_back(EK::Point_2(EK::FT(v[0]), EK::FT(v[1])));
  return p;
}

QRing from_cgal(const Polygon2& p) {
  QRing r;
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
    r.push_back({Q(CGAL::exact(it->x())), Q(CGAL::exact(it->y()))});
  return r;
}

// A receiver: one scene triangle clipped to the box, in its plane frame.
struct Receiver {
  std::size_t t = 0;
  PlaneFrame<Q> frame;
  QRing ring;             // ccw, in projection coordinates
  std::vector<Q3> ring3;  // the same, lifted to 3-D
  Q3 centroid;
};

// The visible part of a receiver from one viewpoint: all of it, none of it, or a polygon set.
struct Visible {
  enum Kind { All, None, Some } kind = All;
  PolySet set;
};

}  // namespace

struct ExactReference::Impl {
  const Scene& scene;
  std::vector<IK::Triangle_3> tris;
  AabbTree tree;

  explicit Impl(const Scene& s) : scene(s) {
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
  void integrate(const PlaneFrame<Q>& f, const std::vector<QRing>& rings, const Q3& x, const Q3& invh,
                 std::size_t t, bool keep, Domain& d) const {
    if (rings.empty() || rings[0].empty()) return;
    SqrtSum F, A;
    integrate_rings(f, rings, x, invh, F, A);  // the closed form (exact_piece.h)
    d.factor.add(F);
    d.area.add(A);
    if (keep) {
      DomainPiece piece;
      piece.triangle = t;
      for (const auto& r : rings) {
        std::vector<Vec3> rr;
        for (const auto& p : r) {
          Q3 P = f.lift(p);
          rr.push_back({P[0].get_d(), P[1].get_d(), P[2].get_d()});
        }
        piece.rings.push_back(std::move(rr));
      }
      piece.area = A;
      piece.kernel_integral = F;
      piece.exact = std::make_shared<const ExactPieceGeometry>(ExactPieceGeometry{f, rings});
      d.pieces.push_back(std::move(piece));
    }
  }

  void integrate_set(const Receiver& r, const PolySet& s, const Q3& x, const Q3& invh, bool keep, Domain& d) const {
    std::vector<PolygonWH> pwhs;
    s.polygons_with_holes(std::back_inserter(pwhs));
    for (const auto& pwh : pwhs) {
      std::vector<QRing> rings;
      rings.push_back(from_cgal(pwh.outer_boundary()));
      for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) rings.push_back(from_cgal(*h));
      integrate(r.frame, rings, x, invh, r.t, keep, d);
    }
  }

  // The part of receiver r visible from viewpoint v (exact polygon splitting). `any_shadow` is
  // set when some occluder casts a shadow of positive area on the receiver.
  Visible visible_part(const Receiver& r, const Q3& v, bool& any_shadow) const {
    Visible vis;
    const Q sv = r.frame.side(v);
    if (sv == 0) {  // the viewpoint is in the receiver's plane: seen edge-on, nothing visible
      vis.kind = Visible::None;
      return vis;
    }
    const int sside = sgn(sv);
    // Pyramid conv(v, R): the receiver plane (v's side) and one plane through v per edge.
    std::vector<Halfspace> planes;
    const std::size_t n = r.ring3.size();
    for (std::size_t e = 0; e < n; ++e) {
      Halfspace h{crossq(sub(r.ring3[e], v), sub(r.ring3[(e + 1) % n], v)), v};
      if (h.eval(r.centroid) < 0) h.n = {-h.n[0], -h.n[1], -h.n[2]};
      planes.push_back(h);
    }
    Halfspace base{sside > 0 ? r.frame.N : Q3{-r.frame.N[0], -r.frame.N[1], -r.frame.N[2]}, r.frame.A};
    // Conservative candidates: triangles whose boxes meet the pyramid's bounding box.
    double lo[3], hi[3];
    for (int m = 0; m < 3; ++m) {
      lo[m] = down(v[m]);
      hi[m] = up(v[m]);
      for (const auto& p : r.ring3) {
        lo[m] = std::min(lo[m], down(p[m]));
        hi[m] = std::max(hi[m], up(p[m]));
      }
    }
    std::vector<QRing> shadows;
    for (std::size_t o : in_bbox(CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]))) {
      if (o == r.t) continue;
      QTri ot = qtri(o);
      Q3 on = crossq(sub(ot[1], ot[0]), sub(ot[2], ot[0]));
      if (on[0] == 0 && on[1] == 0 && on[2] == 0) continue;  // degenerate: no area, blocks nothing
      if (dotq(on, sub(v, ot[0])) == 0) continue;           // plane through v: meets (v, p) only at v
      Q b0 = base.eval(ot[0]), b1 = base.eval(ot[1]), b2 = base.eval(ot[2]);
      if (b0 == 0 && b1 == 0 && b2 == 0) continue;  // coplanar with the receiver: never blocks
      if (b0 < 0 && b1 < 0 && b2 < 0) continue;     // entirely behind the receiver plane
      bool out = false;
      for (const auto& h : planes)
        if (h.eval(ot[0]) < 0 && h.eval(ot[1]) < 0 && h.eval(ot[2]) < 0) {
          out = true;
          break;
        }
      if (out) continue;
      std::vector<Q3> poly = {ot[0], ot[1], ot[2]};
      poly = clip3(poly, base);
      for (const auto& h : planes) {
        if (poly.size() < 3) break;
        poly = clip3(poly, h);
      }
      if (poly.size() < 3) continue;
      // Central projection from v onto the receiver plane: p = v + (q - v) s(v) / (s(v) - s(q)).
      // Inside the pyramid s(q) lies between 0 and s(v) and equals s(v) only at v, which is not
      // on the occluder (its plane does not contain v), so the division is safe.
      QRing sh;
      for (const auto& q : poly) {
        Q sq = r.frame.side(q);
        Q ratio = sv / (sv - sq);
        sh.push_back({v[r.frame.i] + (q[r.frame.i] - v[r.frame.i]) * ratio,
                      v[r.frame.j] + (q[r.frame.j] - v[r.frame.j]) * ratio});
      }
      sh = simplify_ring(sh);
      if (sh.empty()) continue;
      Q a2 = ring_area2(sh);
      if (a2 == 0) continue;
      if (a2 < 0) std::reverse(sh.begin(), sh.end());
      shadows.push_back(std::move(sh));
    }
    if (shadows.empty()) return vis;  // All
    any_shadow = true;
    std::vector<Polygon2> polys;
    for (const auto& s : shadows) polys.push_back(to_cgal(s));
    PolySet shadow;
    shadow.join(polys.begin(), polys.end());
    vis.set = PolySet(to_cgal(r.ring));
    vis.set.difference(shadow);
    vis.kind = vis.set.is_empty() ? Visible::None : Visible::Some;
    return vis;
  }

  // Clips every candidate triangle to the box lo..hi.
  std::vector<Receiver> receivers(const Q3& lo, const Q3& hi) const {
    std::vector<Receiver> rs;
    CGAL::Bbox_3 bb(down(lo[0]), down(lo[1]), down(lo[2]), up(hi[0]), up(hi[1]), up(hi[2]));
    for (std::size_t t : in_bbox(bb)) {
      Receiver r;
      r.t = t;
      QTri tr = qtri(t);
      if (!r.frame.init(tr)) continue;  // degenerate triangle: zero area
      QRing ring = r.frame.ccw_ring(tr);
      for (const auto& hp : r.frame.box_halfplanes(lo, hi)) {
        ring = clip_halfplane(ring, hp);
        if (ring.size() < 3) break;
      }
      ring = simplify_ring(ring);
      if (ring.empty() || ring_area2(ring) == 0) continue;
      r.ring = ring;
      r.centroid = {0, 0, 0};
      for (const auto& p : ring) {
        Q3 P = r.frame.lift(p);
        for (int m = 0; m < 3; ++m) r.centroid[m] += P[m];
        r.ring3.push_back(P);
      }
      for (int m = 0; m < 3; ++m) r.centroid[m] /= Q(long(ring.size()));
      rs.push_back(std::move(r));
    }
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
    if (impl_->blocks(t, a, b)) return false;
  }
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
  Q3 x = q3(xd), lo, hi, invh;
  for (int m = 0; m < 3; ++m) {
    Q h(k.h[m]);
    lo[m] = x[m] - h;
    hi[m] = x[m] + h;
    invh[m] = 1 / h;
  }
  // The plane's part inside the box projects into the box's rectangle on axes i, j.
  QRing ring = {{lo[f.i], lo[f.j]}, {hi[f.i], lo[f.j]}, {hi[f.i], hi[f.j]}, {lo[f.i], hi[f.j]}};
  for (const auto& hp : f.box_halfplanes(lo, hi)) {
    ring = clip_halfplane(ring, hp);
    if (ring.size() < 3) return zero;
  }
  ring = simplify_ring(ring);
  if (ring.empty()) return zero;
  Domain d;
  impl_->integrate(f, {ring}, x, invh, t, false, d);
  return d.factor;
}

ExactQueryResult ExactReference::query(const KernelBox& k, const Vec3& xd, const std::optional<Vec3>& yd,
                                       const std::vector<Vec3>& ancestors, const std::vector<PhotonProbe>& photons,
                                       const ExactOptions& opt) const {
  auto t0 = std::chrono::steady_clock::now();
  ExactQueryResult res;
  Q3 x = q3(xd), lo, hi, invh;
  for (int m = 0; m < 3; ++m) {
    Q h(k.h[m]);
    lo[m] = x[m] - h;
    hi[m] = x[m] + h;
    invh[m] = 1 / h;
  }
  const std::vector<Receiver> rs = impl_->receivers(lo, hi);
  for (const auto& r : rs) impl_->integrate(r.frame, {r.ring}, x, invh, r.t, opt.keep_pieces, res.full);

  if (!yd) {
    res.skipped.push_back("observer: no observer given");
  } else {
    const Q3 y = q3(*yd);
    res.observer.emplace();
    if (opt.hidden) res.hidden.emplace();
    std::vector<Visible> vy(rs.size());
    bool any_y = false;
    for (std::size_t i = 0; i < rs.size(); ++i) {
      vy[i] = impl_->visible_part(rs[i], y, any_y);
      if (vy[i].kind == Visible::All)
        impl_->integrate(rs[i].frame, {rs[i].ring}, x, invh, rs[i].t, opt.keep_pieces, *res.observer);
      else if (vy[i].kind == Visible::Some)
        impl_->integrate_set(rs[i], vy[i].set, x, invh, opt.keep_pieces, *res.observer);
      // Hidden: the receiver minus its visible set (exact difference), all of it when none is seen.
      if (opt.hidden && vy[i].kind == Visible::None)
        impl_->integrate(rs[i].frame, {rs[i].ring}, x, invh, rs[i].t, opt.keep_pieces, *res.hidden);
      else if (opt.hidden && vy[i].kind == Visible::Some) {
        PolySet h(to_cgal(rs[i].ring));
        h.difference(vy[i].set);
        impl_->integrate_set(rs[i], h, x, invh, opt.keep_pieces, *res.hidden);
      }
    }
    if (!any_y) res.skipped.push_back("observer_visibility: no occluder meets the pyramid of any receiver");
    if (ancestors.empty()) res.skipped.push_back("ancestors: none given");
    else if (!opt.ancestors) res.skipped.push_back("ancestors: not asked for");
    else {
      for (std::size_t j = 0; j < ancestors.size(); ++j) {
        const Q3 a = q3(ancestors[j]);
        Domain d;
        bool any_a = false;
        for (std::size_t i = 0; i < rs.size(); ++i) {
          if (vy[i].kind == Visible::None) continue;
          Visible va = impl_->visible_part(rs[i], a, any_a);
          if (va.kind == Visible::None) continue;
          if (va.kind == Visible::All) {
            if (vy[i].kind == Visible::All)
              impl_->integrate(rs[i].frame, {rs[i].ring}, x, invh, rs[i].t, opt.keep_pieces, d);
            else
              impl_->integrate_set(rs[i], vy[i].set, x, invh, opt.keep_pieces, d);
          } else {
            PolySet s = va.set;
            if (vy[i].kind == Visible::Some) s.intersection(vy[i].set);
            impl_->integrate_set(rs[i], s, x, invh, opt.keep_pieces, d);
          }
        }
        if (!any_a) res.skipped.push_back("ancestor_visibility[" + std::to_string(j) + "]: no occluder meets the pyramid of any receiver");
        res.ancestors.push_back(std::move(d));
      }
    }
    for (const auto& ph : photons)
      res.photons.push_back({visible(*yd, ph.p), visible(ph.ancestor, xd)});
  }
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace vkd
