#include "vkd/closed_form.h"

#include "vkd/double_double.h"
#include "vkd/piece_finish.h"

#include <algorithm>
#include <cmath>

namespace vkd {

std::vector<ClippedPiece> clipped_pieces(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x,
                                         const std::vector<std::size_t>* candidates, bool integrate) {
  std::vector<ClippedPiece> pieces;
  const std::array<DD, 3> lo = {-k.h[0], -k.h[1], -k.h[2]}, hi = {k.h[0], k.h[1], k.h[2]};
  const std::size_t n = candidates ? candidates->size() : triangles.size();
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t ti = candidates ? (*candidates)[c] : c;
    const Triangle& t = triangles[ti];
    bool out = false;
    for (int m = 0; m < 3 && !out; ++m) {
      // conservative: rounding of the differences is far below the margin kept (a relative 2^-40)
      const double mn = std::min({t[0][m], t[1][m], t[2][m]}) - x[m], mx = std::max({t[0][m], t[1][m], t[2][m]}) - x[m];
      const double slack = 0x1p-40 * (std::fabs(x[m]) + std::fabs(mn) + std::fabs(mx));
      out = mn > k.h[m] + slack || mx < -k.h[m] - slack;
    }
    if (out) continue;
    // local coordinates p - x, exactly (TwoSum): no rounding before the algorithm starts
    std::array<std::array<DD, 3>, 3> loc;
    for (int v = 0; v < 3; ++v)
      for (int m = 0; m < 3; ++m) loc[v][m] = DD::two_sum(t[v][m], -x[m]);
    PlaneFrame<DD> f;
    if (!f.init(loc)) continue;
    std::vector<Pt2<DD>> ring = f.ccw_ring(loc);
    bool inside = true;  // a triangle inside the box is its own clipped piece: skip the clipping
    for (int v = 0; v < 3; ++v)
      for (int m = 0; m < 3; ++m) inside = inside && loc[v][m] >= lo[m] && loc[v][m] <= hi[m];
    if (!inside) ring = f.clip_to_box(std::move(ring), lo, hi);
    if (ring.size() < 3) continue;
    RingIntegral<DD> ri;
    if (!integrate)  // the area alone, by the shoelace formula of the fan
      for (std::size_t e = 1; e + 1 < ring.size(); ++e) ri.area += cross2(ring[0], ring[e], ring[e + 1]) / DD(2);
    const std::array<DD, 3> hd = {k.h[0], k.h[1], k.h[2]};
    auto to_u = [&](const Pt2<DD>& p) {
      auto P = f.lift(p);
      return std::array<DD, 3>{P[0] / hd[0], P[1] / hd[1], P[2] / hd[2]};
    };
    if (integrate) add_ring(ri, ring, ring[0], to_u);
    const PieceValues<DD> v = finish_piece(ri, area_element(f));
    ClippedPiece pc;
    pc.triangle = ti;
    if (ri.kernel > DD(0)) pc.factor = double(v.factor);
    if (ri.area > DD(0)) pc.area = double(v.area);
    if (!(pc.area > 0)) continue;
    // the double-precision frame and rings the samplers use
    PlaneFrame<double>& fd = pc.frame;
    for (int m = 0; m < 3; ++m) {
      fd.A[m] = double(f.A[m]);
      fd.N[m] = double(f.N[m]);
    }
    fd.k = f.k;
    fd.i = f.i;
    fd.j = f.j;
    fd.alpha = double(f.alpha);
    fd.beta = double(f.beta);
    fd.gamma = double(f.gamma);
    for (const auto& p : ring) {
      pc.ring.push_back({double(p[0]), double(p[1])});
      const auto P = f.lift(p);
      pc.ring3.push_back({double(P[0]), double(P[1]), double(P[2])});
    }
    pieces.push_back(std::move(pc));
  }
  return pieces;
}

ClosedForm closed_form_full(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x) {
  // compensated sums (double-double): a million pieces add no more than one rounding
  DD full = 0, area = 0;
  for (const ClippedPiece& p : clipped_pieces(triangles, k, x)) {
    full += DD(p.factor);
    area += DD(p.area);
  }
  return {double(full), double(area)};
}

}  // namespace vkd
