#include "fast/estimator.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "fast/sample_table.h"

namespace vkd::fast {

std::unique_ptr<Estimator> make_mc();
std::unique_ptr<Estimator> make_mc_stratified();
std::unique_ptr<Estimator> make_mc_cv();

std::unique_ptr<Estimator> make_estimator(FactorMethod m) {
  switch (m) {
    case FactorMethod::Mc: return make_mc();
    case FactorMethod::McStratified: return make_mc_stratified();
    case FactorMethod::McCv: return make_mc_cv();
    default: return nullptr;
  }
}

std::unique_ptr<Estimator> make_estimator(const std::string& name) {
  for (const auto& [n, m] : kFactorMethodNames)
    if (name == n) return make_estimator(m);
  return nullptr;
}

std::vector<ClippedPiece> box_pieces(const FastScene& s, const KernelBox& k, const Vec3& x, bool integrate) {
  const std::vector<std::size_t> cand = s.rays.box_candidates(x - k.h, x + k.h);
  return clipped_pieces(s.triangles, k, x, &cand, integrate);
}

namespace {

// A convex ring of at most 3 + 6 vertices (a triangle clipped by six planes).
struct Ring {
  std::array<Vec3, 12> p;
  int n = 0;
};

// The part of `in` with s * (q[m] - c) >= 0 (s = +1: q[m] >= c, s = -1: q[m] <= c); crossing
// points get q[m] = c exactly. clip_halfplane's vertex order (each kept vertex, then the crossing
// after it) and its removal of consecutive duplicates.
void clip_plane(const Ring& in, int m, double s, double c, Ring& out) {
  out.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const Vec3& a = in.p[i];
    const Vec3& b = in.p[(i + 1) % in.n];
    const double fa = s * (a[m] - c), fb = s * (b[m] - c);
    if (fa >= 0) out.p[out.n++] = a;
    if ((fa > 0 && fb < 0) || (fa < 0 && fb > 0)) {
      const double t = fa / (fa - fb);
      Vec3 q = a + t * (b - a);
      q[m] = c;
      out.p[out.n++] = q;
    }
  }
  int n = 0;
  for (int i = 0; i < out.n; ++i)
    if (n == 0 || out.p[n - 1] != out.p[i]) out.p[n++] = out.p[i];
  while (n > 1 && out.p[0] == out.p[n - 1]) --n;
  out.n = n;
}

}  // namespace

std::vector<ClippedPiece> box_polygons(const FastScene& s, const KernelBox& k, const Vec3& x) {
  const std::vector<std::size_t> cand = s.rays.box_candidates(x - k.h, x + k.h);
  std::vector<ClippedPiece> pieces;
  pieces.reserve(cand.size());
  Ring a, b;
  for (const std::size_t ti : cand) {
    const Triangle& t = s.triangles[ti];
    if (outside_box(t, k, x)) continue;
    Vec3 l[3];
    bool inside = true;
    for (int v = 0; v < 3; ++v) {
      l[v] = t[v] - x;
      for (int m = 0; m < 3; ++m) inside = inside && std::fabs(l[v][m]) <= k.h[m];
    }
    // the plane frame's axes (PlaneFrame::init): k the largest |N_k|, i = k + 1, j = k + 2
    const Vec3 N = cross(l[1] - l[0], l[2] - l[0]);
    int kk = 0;
    for (int m = 1; m < 3; ++m)
      if (std::fabs(N[m]) > std::fabs(N[kk])) kk = m;
    if (N[kk] == 0) continue;  // degenerate: no plane, no area
    // the ring of the double-double path: ccw in the frame, from the first vertex, clipped by
    // the same planes in the same order (PlaneFrame::clip_to_box)
    a.n = 3;
    a.p[0] = l[0];
    a.p[1] = N[kk] < 0 ? l[2] : l[1];
    a.p[2] = N[kk] < 0 ? l[1] : l[2];
    bool empty = false;
    if (!inside)
      for (const int m : {(kk + 1) % 3, (kk + 2) % 3, kk}) {
        clip_plane(a, m, 1, -k.h[m], b);
        if ((empty = b.n < 3)) break;
        clip_plane(b, m, -1, k.h[m], a);
        if ((empty = a.n < 3)) break;
      }
    if (empty) continue;
    Vec3 sum{0, 0, 0};
    for (int e = 1; e + 1 < a.n; ++e) sum = sum + cross(a.p[e] - a.p[0], a.p[e + 1] - a.p[0]);
    const double area = 0.5 * std::sqrt(dot(sum, sum));
    if (!(area > 0)) continue;
    ClippedPiece pc;
    pc.triangle = ti;
    pc.area = area;
    pc.ring3.assign(a.p.begin(), a.p.begin() + a.n);
    pieces.push_back(std::move(pc));
  }
  return pieces;
}

std::vector<double> factor_values(const QueryEstimate& e) {
  std::vector<double> v{e.full.value};
  if (e.observer) {
    v.push_back(e.observer->value);
    for (const auto& a : e.ancestors) v.push_back(a.value);
  }
  return v;
}

QueryEstimate new_estimate(const std::vector<ClippedPiece>& pieces, std::size_t samples) {
  QueryEstimate e;
  e.samples = long(samples);
  for (const auto& p : pieces) e.area_full += p.area;
  return e;
}

void finish_estimate(QueryEstimate& e, std::size_t M, const std::function<Value(std::size_t)>& value,
                     const std::function<double(std::size_t)>& area, std::chrono::steady_clock::time_point t0) {
  fill_visible_factors(e, M, value, area);
  e.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Value scaled_mean(double A, std::size_t n, const std::function<double(std::size_t)>& g) {
  const MeanSe m = mean_se(0, n, g);
  return {A * m.mean, A > 0 ? A * m.se : 0.0};
}

void fill_visible_factors(QueryEstimate& e, std::size_t M, const std::function<Value(std::size_t)>& value,
                          const std::function<double(std::size_t)>& area) {
  if (M <= 1) return;
  e.observer = value(1);
  e.area_observer = area(M + 1);
  for (std::size_t j = 2; j < M; ++j) {
    e.ancestors.push_back(value(j));
    e.area_ancestors.push_back(area(M + j));
  }
}

std::vector<std::string> estimator_names() {
  std::vector<std::string> v;
  for (const auto& [n, m] : kFactorMethodNames)
    if (is_stochastic(m)) v.push_back(n);
  return v;
}

}  // namespace vkd::fast
