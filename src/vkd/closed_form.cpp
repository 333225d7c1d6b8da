#include "vkd/closed_form.h"

#include <algorithm>
#include <cmath>

namespace vkd {

std::vector<ClippedPiece> clipped_pieces(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x,
                                         const std::vector<std::size_t>* candidates, bool integrate) {
  std::vector<ClippedPiece> pieces;
  const std::array<double, 3> lo = {-k.h[0], -k.h[1], -k.h[2]}, hi = {k.h[0], k.h[1], k.h[2]};
  const std::size_t n = candidates ? candidates->size() : triangles.size();
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t ti = candidates ? (*candidates)[c] : c;
    const Triangle& t = triangles[ti];
    bool out = false;
    for (int m = 0; m < 3 && !out; ++m) {
      double mn = std::min({t[0][m], t[1][m], t[2][m]}) - x[m], mx = std::max({t[0][m], t[1][m], t[2][m]}) - x[m];
      out = mn > hi[m] || mx < lo[m];
    }
    if (out) continue;
    std::array<std::array<double, 3>, 3> loc;
    for (int v = 0; v < 3; ++v)
      for (int m = 0; m < 3; ++m) loc[v][m] = t[v][m] - x[m];
    ClippedPiece pc;
    pc.triangle = ti;
    PlaneFrame<double>& f = pc.frame;
    if (!f.init(loc)) continue;
    std::vector<Pt2<double>> ring = f.ccw_ring(loc);
    bool inside = true;  // a triangle inside the box is its own clipped piece: skip the clipping
    for (int v = 0; v < 3; ++v)
      for (int m = 0; m < 3; ++m) inside = inside && loc[v][m] >= lo[m] && loc[v][m] <= hi[m];
    if (!inside)
      for (const auto& hp : f.box_halfplanes(lo, hi)) {
        ring = clip_halfplane(ring, hp);
        if (ring.size() < 3) break;
      }
    if (ring.size() < 3) continue;
    RingIntegral<double> ri;
    if (!integrate) {  // the area alone, by the shoelace formula of the fan
      for (std::size_t e = 1; e + 1 < ring.size(); ++e) ri.area += cross2(ring[0], ring[e], ring[e + 1]) / 2;
    }
    auto to_u = [&](const Pt2<double>& p) {
      auto P = f.lift(p);
      return std::array<double, 3>{P[0] / k.h[0], P[1] / k.h[1], P[2] / k.h[2]};
    };
    if (integrate) add_ring(ri, ring, ring[0], to_u);
    const double elem = std::sqrt(f.N[0] * f.N[0] + f.N[1] * f.N[1] + f.N[2] * f.N[2]) / std::fabs(f.N[f.k]);
    if (ri.kernel > 0) pc.factor = ri.kernel * elem * (27.0 / 64.0);
    if (ri.area > 0) pc.area = ri.area * elem;
    if (!(pc.area > 0)) continue;
    for (const auto& p : ring) pc.ring3.push_back(f.lift(p));
    pc.ring = std::move(ring);
    pieces.push_back(std::move(pc));
  }
  return pieces;
}

ClosedForm closed_form_full(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x) {
  ClosedForm r;
  for (const ClippedPiece& p : clipped_pieces(triangles, k, x)) {
    r.full += p.factor;
    r.area += p.area;
  }
  return r;
}

}  // namespace vkd
