// labelled_clip.h: a scene triangle's ring clipped to the box B(x) in its plane frame, exactly
// as PlaneFrame::clip_to_box and simplify_ring give it (the same points), with what each point and
// edge is on the triangle: the vertex a point is, the triangle edge an edge lies on. The exact
// receivers hand those to the arrangements (split_receiver: incidences known by construction).
// Internal to the exact reference.
#pragma once
#include <array>
#include <utility>
#include <vector>

#include "vkd/exact_rational.h"  // Q, QP2, QRing, collinear_q
#include "vkd/plane_frame.h"

namespace vkd::exact_detail {

/// A ring with a label per edge and per vertex: edge k runs from ring[k] to ring[k + 1] on the
/// line labelled lines[k] (a triangle edge: 0 for its vertices 0, 1; 1 for 1, 2; 2 for 2, 0; or -1
/// for a line of the box); ring[k] is the triangle's vertex vertices[k] (0..2), or a cut (-1).
struct LabelledRing {
  QRing ring;
  std::vector<int> lines, vertices;
};

/// The scene triangle's vertex (0..2) at position p of its ccw ring (PlaneFrame::ccw_ring: 0, 1,
/// 2, or 0, 2, 1 when N_k < 0).
inline int ccw_ring_vertex(int p, const PlaneFrame<Q>& f) { return f.N[f.k] < 0 && p != 0 ? 3 - p : p; }
/// The triangle edge between vertices a and b (labels as LabelledRing's).
inline int triangle_edge(int a, int b) {
  if (a > b) std::swap(a, b);
  return a == 0 ? (b == 1 ? 0 : 2) : 1;
}

/// clip_halfplane (polygon_integral.h), the very same points, with the labels carried: an edge
/// that leaves a point on the clip line (a cut where the ring exits, or a kept vertex on the line
/// whose next vertex is outside) runs along the clip line (label -1); every other output edge is a
/// piece of the input edge it comes from; a kept point keeps its vertex label, a cut has none.
inline void clip_labelled(LabelledRing& r, const std::array<Q, 3>& c) {
  const QRing& poly = r.ring;
  const std::size_t n = poly.size();
  LabelledRing out;
  if (n == 0) {
    r = std::move(out);
    return;
  }
  // A line of the box in the frame's projection (axis a: c = (+-1 on a, 0, c2), p_a = -+c2) takes
  // f = +-p_a + c2 and cuts at p_a = that bound, which is what the general formulas give exactly
  // (p_i + t (p_j - p_i) on axis a is p_i,a - (p_i,a - bound) = bound): the same rationals, fewer
  // products and gcds.
  auto unit = [](const Q& q) { return q == 1 ? 1 : q == -1 ? -1 : 0; };
  const int axis = c[1] == 0 && unit(c[0]) != 0 ? 0 : c[0] == 0 && unit(c[1]) != 0 ? 1 : -1;
  const int sign = axis < 0 ? 0 : unit(c[std::size_t(axis)]);
  std::vector<Q> f(n);
  for (std::size_t i = 0; i < n; ++i)
    if (axis < 0) f[i] = c[0] * poly[i][0] + c[1] * poly[i][1] + c[2];
    else if (sign > 0) f[i] = poly[i][std::size_t(axis)] + c[2];
    else f[i] = c[2] - poly[i][std::size_t(axis)];
  out.ring.reserve(n + 1);
  out.lines.reserve(n + 1);
  out.vertices.reserve(n + 1);
  auto emit = [&](const QP2& p, int line, int vertex) {
    if (out.ring.empty() || out.ring.back() != p) {
      out.ring.push_back(p);
      out.lines.push_back(line);
      out.vertices.push_back(vertex);
    } else {
      out.lines.back() = line;  // the same point again: its edge on is the later one's
      if (out.vertices.back() < 0) out.vertices.back() = vertex;
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (f[i] >= 0) emit(poly[i], f[i] == 0 && f[j] < 0 ? -1 : r.lines[i], r.vertices[i]);
    if ((f[i] > 0 && f[j] < 0) || (f[i] < 0 && f[j] > 0)) {
      const Q t = f[i] / (f[i] - f[j]);
      QP2 p;
      if (axis < 0) {
        p = QP2{poly[i][0] + t * (poly[j][0] - poly[i][0]), poly[i][1] + t * (poly[j][1] - poly[i][1])};
      } else {
        const std::size_t a = std::size_t(axis), o = 1 - a;
        p[a] = sign > 0 ? Q(-c[2]) : c[2];
        p[o] = poly[i][o] + t * (poly[j][o] - poly[i][o]);
      }
      emit(p, f[i] > 0 ? -1 : r.lines[i], -1);
    }
  }
  while (out.ring.size() > 1 && out.ring.front() == out.ring.back()) {
    if (out.vertices.front() < 0) out.vertices.front() = out.vertices.back();
    out.ring.pop_back();
    out.lines.pop_back();
    out.vertices.pop_back();
  }
  r = std::move(out);
}

/// simplify_ring (exact_rational.h), the very same ring, with the labels: a dropped repeated
/// point's edge label goes to the point kept before it, and where a collinear vertex goes, the
/// merged edge keeps a triangle edge's label if either of its two pieces had one (both lie on one
/// line).
inline void simplify_labelled(LabelledRing& in) {
  LabelledRing r;
  for (std::size_t k = 0; k < in.ring.size(); ++k) {
    if (r.ring.empty() || !(r.ring.back() == in.ring[k])) {
      r.ring.push_back(in.ring[k]);
      r.lines.push_back(in.lines[k]);
      r.vertices.push_back(in.vertices[k]);
    } else {
      r.lines.back() = in.lines[k];
      if (r.vertices.back() < 0) r.vertices.back() = in.vertices[k];
    }
  }
  while (r.ring.size() > 1 && r.ring.front() == r.ring.back()) {
    if (r.vertices.front() < 0) r.vertices.front() = r.vertices.back();
    r.ring.pop_back();
    r.lines.pop_back();
    r.vertices.pop_back();
  }
  bool changed = true;
  while (changed && r.ring.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < r.ring.size() && r.ring.size() >= 3; ++i) {
      const std::size_t h = (i + r.ring.size() - 1) % r.ring.size();
      if (collinear_q(r.ring[h], r.ring[i], r.ring[(i + 1) % r.ring.size()])) {
        if (r.lines[h] < 0) r.lines[h] = r.lines[i];
        r.ring.erase(r.ring.begin() + long(i));
        r.lines.erase(r.lines.begin() + long(i));
        r.vertices.erase(r.vertices.begin() + long(i));
        changed = true;
        break;
      }
    }
  }
  if (r.ring.size() < 3) r = {};
  in = std::move(r);
}

/// simplify_ring(f.clip_to_box(tri_ring, lo, hi, keeps)) with its labels: tri_ring is
/// f.ccw_ring of the triangle (its vertices in that order).
inline LabelledRing clip_triangle_labelled(const PlaneFrame<Q>& f, const QRing& tri_ring, const Q3& lo, const Q3& hi,
                                           const std::array<std::array<bool, 2>, 3>& keeps) {
  LabelledRing lr{tri_ring, {}, {}};
  for (int e = 0; e < 3; ++e) {  // ring edge e, from tri_ring[e]: the triangle edge of its two vertices
    const int va = ccw_ring_vertex(e, f), vb = ccw_ring_vertex((e + 1) % 3, f);
    lr.lines.push_back(triangle_edge(va, vb));
    lr.vertices.push_back(va);
  }
  bool small = false;
  for (int m : {f.i, f.j, f.k})
    for (int sd = 0; sd < 2 && !small; ++sd) {
      if (keeps[std::size_t(m)][std::size_t(sd)]) continue;
      clip_labelled(lr, f.box_halfplane(m, sd, lo, hi));
      small = lr.ring.size() < 3;
    }
  simplify_labelled(lr);
  return lr;
}

}  // namespace vkd::exact_detail
