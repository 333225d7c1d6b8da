#include "fast/surface_sampler.h"

#include <algorithm>
#include <cmath>

namespace vkd::fast {

SurfaceSampler::SurfaceSampler(const std::vector<ClippedPiece>& pieces) {
  std::size_t nf = 0;
  for (const auto& p : pieces) nf += p.ring3.size() >= 3 ? p.ring3.size() - 2 : 0;
  fans_.reserve(nf);
  cdf_.reserve(nf);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const auto& r = pieces[i].ring3;
    for (std::size_t e = 1; e + 1 < r.size(); ++e) {
      const double a = 0.5 * std::sqrt(dot(cross(r[e] - r[0], r[e + 1] - r[0]), cross(r[e] - r[0], r[e + 1] - r[0])));
      if (!(a > 0)) continue;
      fans_.push_back({r[0], r[e], r[e + 1], i});
      total_ += a;
      cdf_.push_back(total_);
    }
  }
  const std::size_t G = fans_.size();
  guide_.resize(G);
  std::size_t f = 0;
  for (std::size_t j = 0; j < G; ++j) {
    const double t = double(j) / double(G) * total_;
    while (f < G && cdf_[f] <= t) ++f;
    guide_[j] = f;
  }
}

SurfacePoint SurfaceSampler::map(double u1, double u2) const {
  SurfacePoint s;
  if (fans_.empty()) return s;
  const double t = u1 * total_;
  // the first fan with cdf > t (std::upper_bound's answer), from the guide table's guess
  const std::size_t G = fans_.size();
  std::size_t f = guide_[std::min(G - 1, std::size_t(u1 * double(G)))];
  while (f > 0 && cdf_[f - 1] > t) --f;
  while (f < G && cdf_[f] <= t) ++f;
  if (f >= G) f = G - 1;
  const double lo = f == 0 ? 0.0 : cdf_[f - 1], hi = cdf_[f];
  double v = (t - lo) / (hi - lo);
  v = std::min(std::max(v, 0.0), 1.0);
  const double su = std::sqrt(v);
  const Fan& F = fans_[f];
  const double wa = 1 - su, wb = su * (1 - u2), wc = su * u2;
  for (int k = 0; k < 3; ++k) s.local[k] = wa * F.a[k] + wb * F.b[k] + wc * F.c[k];
  s.piece = F.piece;
  return s;
}

}  // namespace vkd::fast
