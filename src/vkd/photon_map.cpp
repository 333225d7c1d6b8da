#include "vkd/photon_map.h"

#include <algorithm>

namespace vkd {

PhotonMap::PhotonMap(std::vector<Photon> photons) : photons_(std::move(photons)) {
  order_.resize(photons_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  if (!order_.empty()) build(0, order_.size());
}

int PhotonMap::build(std::size_t begin, std::size_t end) {
  Node n;
  n.begin = begin;
  n.end = end;
  n.lo = n.hi = photons_[order_[begin]].p;
  for (std::size_t i = begin; i < end; ++i)
    for (int m = 0; m < 3; ++m) {
      n.lo[m] = std::min(n.lo[m], photons_[order_[i]].p[m]);
      n.hi[m] = std::max(n.hi[m], photons_[order_[i]].p[m]);
    }
  int id = int(nodes_.size());
  nodes_.push_back(n);
  if (end - begin > 16) {
    int axis = 0;
    for (int m = 1; m < 3; ++m)
      if (n.hi[m] - n.lo[m] > n.hi[axis] - n.lo[axis]) axis = m;
    std::size_t mid = (begin + end) / 2;
    std::nth_element(order_.begin() + long(begin), order_.begin() + long(mid), order_.begin() + long(end),
                     [&](std::size_t a, std::size_t b) { return photons_[a].p[axis] < photons_[b].p[axis]; });
    int l = build(begin, mid);
    int r = build(mid, end);
    nodes_[std::size_t(id)].left = l;
    nodes_[std::size_t(id)].right = r;
  }
  return id;
}

std::vector<std::size_t> PhotonMap::in_box(const Vec3& lo, const Vec3& hi) const {
  std::vector<std::size_t> out;
  if (nodes_.empty()) return out;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const Node& n = nodes_[std::size_t(stack.back())];
    stack.pop_back();
    bool disjoint = false;
    for (int m = 0; m < 3; ++m) disjoint = disjoint || n.hi[m] < lo[m] || n.lo[m] > hi[m];
    if (disjoint) continue;
    if (n.left < 0) {
      for (std::size_t i = n.begin; i < n.end; ++i) {
        const Vec3& p = photons_[order_[i]].p;
        if (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] && p[2] <= hi[2])
          out.push_back(order_[i]);
      }
    } else {
      stack.push_back(n.left);
      stack.push_back(n.right);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace vkd
