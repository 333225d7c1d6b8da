#include "fast/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vkd::fast {

namespace {

// Upper bound of n . p + d over the box lo..hi, plus a margin for the rounding of the sum.
bool outside(const HalfSpace& h, const Vec3& lo, const Vec3& hi) {
  double s = h.d, mag = std::fabs(h.d);
  for (int m = 0; m < 3; ++m) {
    const double c = h.n[m] >= 0 ? hi[m] : lo[m];
    s += h.n[m] * c;
    mag += std::fabs(h.n[m] * c);
  }
  return s < -1e-9 * mag;
}

bool apart(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  for (int m = 0; m < 3; ++m)
    if (ahi[m] < blo[m] || bhi[m] < alo[m]) return true;
  return false;
}

}  // namespace

std::vector<HalfSpace> view_hull(const Vec3& v, const Vec3& lo, const Vec3& hi) {
  std::vector<HalfSpace> out;
  auto corner = [&](int c) { return Vec3{c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]}; };
  for (int m = 0; m < 3; ++m) {  // faces: keep x_m >= lo_m unless v is below it, x_m <= hi_m unless above
    Vec3 n{0, 0, 0};
    if (v[m] >= lo[m]) n[m] = 1, out.push_back({n, -lo[m]});
    if (v[m] <= hi[m]) n[m] = -1, out.push_back({n, hi[m]});
  }
  for (int a = 0; a < 8; ++a)
    for (int m = 0; m < 3; ++m) {
      if (a & (1 << m)) continue;
      const Vec3 p = corner(a), q = corner(a | (1 << m));  // a box edge along axis m
      Vec3 n = cross(p - v, q - v);
      if (dot(n, n) == 0) continue;
      double mn = HUGE_VAL, mx = -HUGE_VAL;
      for (int c = 0; c < 8; ++c) {
        const double s = dot(n, corner(c) - v);
        mn = std::min(mn, s), mx = std::max(mx, s);
      }
      if (mn < 0 && mx > 0) continue;  // not a supporting plane: the box lies on both sides
      if (mx <= 0) n = -1.0 * n;
      out.push_back({n, -dot(n, v)});
    }
  return out;
}

TriangleBvh::TriangleBvh(const std::vector<Triangle>& tris) {
  const std::size_t n = tris.size();
  tlo_.resize(n), thi_.resize(n);
  std::vector<Vec3> cen(n);
  for (std::size_t t = 0; t < n; ++t)
    for (int m = 0; m < 3; ++m) {
      tlo_[t][m] = std::min({tris[t][0][m], tris[t][1][m], tris[t][2][m]});
      thi_[t][m] = std::max({tris[t][0][m], tris[t][1][m], tris[t][2][m]});
      cen[t][m] = 0.5 * (tlo_[t][m] + thi_[t][m]);
    }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.reserve(2 * n + 1);  // no reallocation while building
  nodes_.push_back({});
  struct Job {
    std::uint32_t node, first, count;
  };
  std::vector<Job> stack{{0, 0, std::uint32_t(n)}};
  while (!stack.empty()) {
    const Job j = stack.back();
    stack.pop_back();
    Node& nd = nodes_[j.node];
    nd.lo = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, nd.hi = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    Vec3 clo = nd.lo, chi = nd.hi;
    for (std::uint32_t i = j.first; i < j.first + j.count; ++i) {
      const std::uint32_t t = order_[i];
      for (int m = 0; m < 3; ++m) {
        nd.lo[m] = std::min(nd.lo[m], tlo_[t][m]), nd.hi[m] = std::max(nd.hi[m], thi_[t][m]);
        clo[m] = std::min(clo[m], cen[t][m]), chi[m] = std::max(chi[m], cen[t][m]);
      }
    }
    if (j.count <= 4) {
      nd.first = j.first, nd.count = j.count;
      continue;
    }
    int axis = 0;
    for (int m = 1; m < 3; ++m)
      if (chi[m] - clo[m] > chi[axis] - clo[axis]) axis = m;
    const std::uint32_t half = j.count / 2;
    std::nth_element(order_.begin() + j.first, order_.begin() + j.first + half, order_.begin() + j.first + j.count,
                     [&](std::uint32_t a, std::uint32_t b) { return cen[a][axis] < cen[b][axis] || (cen[a][axis] == cen[b][axis] && a < b); });
    const std::uint32_t left = std::uint32_t(nodes_.size());
    nodes_[j.node].first = left, nodes_[j.node].count = 0;  // nd may dangle after the push_backs
    nodes_.push_back({}), nodes_.push_back({});
    stack.push_back({left, j.first, half});
    stack.push_back({left + 1, j.first + half, j.count - half});
  }
}

std::vector<std::size_t> TriangleBvh::in_polytope(const std::vector<HalfSpace>& planes, const Vec3& lo,
                                                  const Vec3& hi) const {
  std::vector<std::size_t> out;
  if (order_.empty()) return out;
  auto rejected = [&](const Vec3& a, const Vec3& b) {
    if (apart(a, b, lo, hi)) return true;
    for (const HalfSpace& h : planes)
      if (outside(h, a, b)) return true;
    return false;
  };
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const Node& nd = nodes_[stack.back()];
    stack.pop_back();
    if (rejected(nd.lo, nd.hi)) continue;
    if (nd.count == 0) {
      stack.push_back(nd.first), stack.push_back(nd.first + 1);
      continue;
    }
    for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i)
      if (!rejected(tlo_[order_[i]], thi_[order_[i]])) out.push_back(order_[i]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace vkd::fast
