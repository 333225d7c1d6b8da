// photon_map.h: a static kd-tree over their positions that answers box queries.
#pragma once
#include <cstddef>
#include <vector>

#include "vkd/geometry.h"
#include "vkd/photon.h"

namespace vkd {

/// A static kd-tree over photon positions.
class PhotonMap {
 public:
  explicit PhotonMap(std::vector<Photon> photons);
  /// Indices of the photons with lo <= p <= hi (closed box), in increasing index order.
  std::vector<std::size_t> in_box(const Vec3& lo, const Vec3& hi) const;
  const std::vector<Photon>& photons() const { return photons_; }

 private:
  struct Node {
    Vec3 lo, hi;            // bounds of the photons below
    std::size_t begin, end; // range in order_
    int left = -1, right = -1;
  };
  int build(std::size_t begin, std::size_t end);
  std::vector<Photon> photons_;
  std::vector<std::size_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace vkd
