#include "vkd/closed_form.h"

#include "vkd/closed_form_fast.h"
#include "vkd/double_double.h"
#include "vkd/piece_finish.h"

#include <algorithm>
#include <cmath>

namespace vkd {

bool outside_box(const Triangle& t, const KernelBox& k, const Vec3& x) {
  for (int m = 0; m < 3; ++m) {
    const double mn = std::min({t[0][m], t[1][m], t[2][m]}) - x[m], mx = std::max({t[0][m], t[1][m], t[2][m]}) - x[m];
    const double slack = 0x1p-40 * (std::fabs(x[m]) + std::fabs(mn) + std::fabs(mx));
    if (mn > k.h[m] + slack || mx < -k.h[m] - slack) return true;
  }
  return false;
}

namespace {

/// One triangle clipped to the box in double-double (the compensated path): its frame and ring,
/// and its ring integrals (the kernel only when `integrate`). False when degenerate or empty.
struct DDPiece {
  PlaneFrame<DD> f;
  std::vector<Pt2<DD>> ring;
  RingIntegral<DD> ri;
};
bool dd_piece(const Triangle& t, const KernelBox& k, const Vec3& x, bool integrate, DDPiece& out) {
  const std::array<DD, 3> lo = {-k.h[0], -k.h[1], -k.h[2]}, hi = {k.h[0], k.h[1], k.h[2]};
  // local coordinates p - x, exactly (TwoSum): no rounding before the algorithm starts
  std::array<std::array<DD, 3>, 3> loc;
  for (int v = 0; v < 3; ++v)
    for (int m = 0; m < 3; ++m) loc[v][m] = DD::two_sum(t[v][m], -x[m]);
  PlaneFrame<DD>& f = out.f;
  if (!f.init(loc)) return false;
  std::vector<Pt2<DD>>& ring = out.ring;
  ring = f.ccw_ring(loc);
  bool inside = true;  // a triangle inside the box is its own clipped piece: skip the clipping
  for (int v = 0; v < 3; ++v)
    for (int m = 0; m < 3; ++m) inside = inside && loc[v][m] >= lo[m] && loc[v][m] <= hi[m];
  if (!inside) ring = f.clip_to_box(std::move(ring), lo, hi);
  if (ring.size() < 3) return false;
  RingIntegral<DD>& ri = out.ri;
  ri = {};
  if (!integrate)  // the area alone, by the shoelace formula of the fan
    for (std::size_t e = 1; e + 1 < ring.size(); ++e) ri.area += cross2(ring[0], ring[e], ring[e + 1]) / DD(2);
  const std::array<DD, 3> hd = {k.h[0], k.h[1], k.h[2]};
  auto to_u = [&](const Pt2<DD>& p) {
    auto P = f.lift(p);
    return std::array<DD, 3>{P[0] / hd[0], P[1] / hd[1], P[2] / hd[2]};
  };
  if (integrate) add_ring(ri, ring, ring[0], to_u);
  return true;
}

}  // namespace

std::vector<ClippedPiece> clipped_pieces(const std::vector<Triangle>& triangles, const KernelBox& k, const Vec3& x,
                                         const std::vector<std::size_t>* candidates, bool integrate) {
  std::vector<ClippedPiece> pieces;
  const std::size_t n = candidates ? candidates->size() : triangles.size();
  DDPiece d;
  for (std::size_t c = 0; c < n; ++c) {
    const std::size_t ti = candidates ? (*candidates)[c] : c;
    const Triangle& t = triangles[ti];
    if (outside_box(t, k, x)) continue;
    // the fast closed form's factor where its bound proves it (closed_form_fast.h); the ring and
    // area from the double-double path, whose clipping the samplers use
    double ffast = 0, afast = 0;
    const bool fast = integrate && fast_closed_form_piece(t, k, x, ffast, afast) == FastPiece::Piece;
    if (!dd_piece(t, k, x, integrate && !fast, d)) continue;
    const PlaneFrame<DD>& f = d.f;
    const std::vector<Pt2<DD>>& ring = d.ring;
    const RingIntegral<DD>& ri = d.ri;  // with `fast`, the area alone (the same sum as add_ring's)
    const PieceValues<DD> v = finish_piece(ri, area_element(f));
    ClippedPiece pc;
    pc.triangle = ti;
    if (fast)
      pc.factor = ffast;
    else if (ri.kernel > DD(0))
      pc.factor = double(v.factor);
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
  // Each triangle by the fast path (closed_form_fast.h) where its error bound proves 2^-44
  // relative, else by the double-double path; no allocation on the fast path.
  DD full = 0, area = 0;
  DDPiece d;
  for (const Triangle& t : triangles) {
    if (outside_box(t, k, x)) continue;
    double f = 0, a = 0;
    const FastPiece r = fast_closed_form_piece(t, k, x, f, a);
    if (r == FastPiece::Empty) continue;
    if (r == FastPiece::Undecided) {
      if (!dd_piece(t, k, x, true, d)) continue;
      const PieceValues<DD> v = finish_piece(d.ri, area_element(d.f));
      a = d.ri.area > DD(0) ? double(v.area) : 0;
      f = d.ri.kernel > DD(0) ? double(v.factor) : 0;
      if (!(a > 0)) continue;
    }
    full += DD(f);
    area += DD(a);
  }
  return {double(full), double(area)};
}

}  // namespace vkd
