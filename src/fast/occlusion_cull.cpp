#include "fast/occlusion_cull.h"

#include <algorithm>
#include <cmath>

namespace vkd::fast {

namespace {
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
constexpr double kTol = 1e-12;
}  // namespace

bool may_be_occluded(const FastScene& s, const ClippedPiece& piece, const Vec3& x, const Vec3& v,
                     const std::vector<std::size_t>& candidates) {
  std::vector<Vec3> R;
  Vec3 lo = v, hi = v, centroid{0, 0, 0};
  for (const auto& p : piece.ring3) {
    R.push_back(x + p);
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], R.back()[k]), hi[k] = std::max(hi[k], R.back()[k]);
    centroid = centroid + (1.0 / double(piece.ring3.size())) * R.back();
  }
  const Triangle& RT = s.triangles[piece.triangle];
  const Vec3 N = cross(RT[1] - RT[0], RT[2] - RT[0]);
  const double sv = dot(N, v - RT[0]);
  if (sv == 0) return true;  // seen edge-on: sampled (its residual is 0), so that its visible area 0 is counted
  const double sgn = sv > 0 ? 1 : -1;
  std::vector<Vec3> side;  // pyramid side planes through v, normals towards the inside
  for (std::size_t e = 0; e < R.size(); ++e) {
    Vec3 n = cross(R[e] - v, R[(e + 1) % R.size()] - v);
    if (dot(n, centroid - v) < 0) n = -1.0 * n;
    side.push_back(n);
  }
  for (std::size_t t : candidates) {
    if (t == piece.triangle) continue;
    const Triangle& T = s.triangles[t];
    bool apart = false;  // bounding boxes apart: cannot meet the pyramid
    for (int k = 0; k < 3 && !apart; ++k)
      apart = std::max({T[0][k], T[1][k], T[2][k]}) < lo[k] || std::min({T[0][k], T[1][k], T[2][k]}) > hi[k];
    if (apart) continue;
    if (dot(cross(T[1] - T[0], T[2] - T[0]), v - T[0]) == 0) continue;  // v in its plane: never blocks
    bool behind = true;
    for (const auto& q : T) behind = behind && sgn * dot(N, q - RT[0]) <= kTol * norm(N) * norm(q - RT[0]);
    if (behind) continue;
    bool outside = false;
    for (const auto& n : side) {
      bool all_out = true;
      for (const auto& q : T) all_out = all_out && dot(n, q - v) < -kTol * norm(n) * norm(q - v);
      if (all_out) {
        outside = true;
        break;
      }
    }
    if (!outside) return true;
  }
  return false;
}

std::vector<unsigned char> may_be_occluded_all(const FastScene& s, const std::vector<ClippedPiece>& pieces,
                                               const KernelBox& k, const Vec3& x, const Vec3& v, std::size_t budget) {
  std::vector<unsigned char> may(pieces.size(), 1);
  if (pieces.empty()) return may;
  Vec3 lo = x - k.h, hi = x + k.h;
  for (int m = 0; m < 3; ++m) lo[m] = std::min(lo[m], v[m]), hi[m] = std::max(hi[m], v[m]);
  const std::vector<std::size_t> cand = s.rays.triangles_near_box(lo, hi);
  if (cand.size() > budget) return may;
  for (std::size_t i = 0; i < pieces.size(); ++i) may[i] = may_be_occluded(s, pieces[i], x, v, cand);
  return may;
}

}  // namespace vkd::fast
