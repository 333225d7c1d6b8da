// plane_frame.h: a triangle's plane, parameterized by two scene axes (projection coordinates).
#pragma once
#include <array>
#include <utility>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/polygon_integral.h"

namespace vkd {

/// The trace, on the plane p_k = alpha p_i + beta p_j + gamma (a frame's axes i, j, k, e.g.
/// PlaneFrame's), of the plane n . p + d = 0 times s: the line a p_i + b p_j + c = 0 with
/// a = s (n_i + n_k alpha), b = s (n_j + n_k beta), c = s (n_k gamma + d), whose value at a point
/// of the first plane is s (n . p + d) there. In any number type: exact, or intervals (with
/// alpha, beta, gamma given as intervals that hold the frame's).
template <class U>
std::array<U, 3> plane_trace(const std::array<U, 3>& n, const U& d, const U& s, int i, int j, int k, const U& alpha,
                             const U& beta, const U& gamma) {
  const auto I = std::size_t(i), J = std::size_t(j), K = std::size_t(k);
  return {U(s * (n[I] + n[K] * alpha)), U(s * (n[J] + n[K] * beta)), U(s * (n[K] * gamma + d))};
}

/// The plane of a non-degenerate triangle ABC, with N = (B-A) x (C-A). Points of the plane are
/// written by their coordinates along axes i = (k+1)%3 and j = (k+2)%3, where k is the axis of the
/// largest |N_k|; the k-coordinate is lifted back from the plane equation. The map is an affine
/// bijection, so areas scale by |N| / |N_k| (the caller's area element, the only square root).
template <class T>
struct PlaneFrame {
  std::array<T, 3> A, N;
  int k = 2, i = 0, j = 1;
  T alpha, beta, gamma;  // p_k = alpha p_i + beta p_j + gamma

  /// False when the triangle is degenerate (N = 0): it has no plane and no area.
  bool init(const std::array<std::array<T, 3>, 3>& tri) {
    A = tri[0];
    N = cross3(sub3(tri[1], tri[0]), sub3(tri[2], tri[0]));
    auto absT = [](const T& v) { return v < T(0) ? T(-v) : v; };
    k = 0;
    for (int m = 1; m < 3; ++m)
      if (absT(N[m]) > absT(N[k])) k = m;
    if (N[k] == T(0)) return false;
    i = (k + 1) % 3;
    j = (k + 2) % 3;
    alpha = -N[i] / N[k];
    beta = -N[j] / N[k];
    gamma = A[k] - alpha * A[i] - beta * A[j];
    return true;
  }
  Pt2<T> project(const std::array<T, 3>& p) const { return {p[i], p[j]}; }
  std::array<T, 3> lift(const Pt2<T>& q) const {
    std::array<T, 3> p;
    p[i] = q[0];
    p[j] = q[1];
    p[k] = alpha * q[0] + beta * q[1] + gamma;
    return p;
  }
  /// Signed value N . (p - A): zero on the plane, its sign tells the side.
  T side(const std::array<T, 3>& p) const { return dot3(N, sub3(p, A)); }
  /// The triangle's vertices in projection coordinates, counter-clockwise.
  std::vector<Pt2<T>> ccw_ring(const std::array<std::array<T, 3>, 3>& tri) const {
    std::vector<Pt2<T>> r = {project(tri[0]), project(tri[1]), project(tri[2])};
    if (N[k] < T(0)) std::swap(r[1], r[2]);
    return r;
  }
  /// The half-plane (c0 p_i + c1 p_j + c2 >= 0) of the box lo <= p <= hi in this frame that bounds
  /// axis m on side s (0: p_m >= lo_m, 1: p_m <= hi_m).
  std::array<T, 3> box_halfplane(int m, int s, const std::array<T, 3>& lo, const std::array<T, 3>& hi) const {
    if (m == k) return s == 0 ? std::array<T, 3>{alpha, beta, gamma - lo[k]} : std::array<T, 3>{-alpha, -beta, hi[k] - gamma};
    const T one(m == i ? 1 : 0), other(m == j ? 1 : 0);
    return s == 0 ? std::array<T, 3>{one, other, -lo[m]} : std::array<T, 3>{-one, -other, hi[m]};
  }
  /// The part of the polygon `ring` (projection coordinates, e.g. ccw_ring()) inside the box
  /// lo <= p <= hi: clipped by the box's six half-planes in this frame (Sutherland-Hodgman);
  /// fewer than 3 points when nothing of it is left; the planes of axes i, j, k in turn, each lower
  /// then upper. The one box clip of the exact, double-double and double paths (the exact receivers
  /// use reference/vkd/labelled_clip.h, the same clip with its points' and edges' labels, tested
  /// against this one). `keeps[m][s]`: the
  /// caller knows that the half-plane of axis m, side s (box_halfplane) holds the whole ring, so
  /// that clipping by it would change nothing: skipped.
  std::vector<Pt2<T>> clip_to_box(std::vector<Pt2<T>> ring, const std::array<T, 3>& lo, const std::array<T, 3>& hi,
                                  const std::array<std::array<bool, 2>, 3>& keeps = {}) const {
    for (int m : {i, j, k})
      for (int s = 0; s < 2; ++s) {
        if (keeps[m][s]) continue;
        ring = clip_halfplane(ring, box_halfplane(m, s, lo, hi));
        if (ring.size() < 3) return ring;
      }
    return ring;
  }
};

}  // namespace vkd
