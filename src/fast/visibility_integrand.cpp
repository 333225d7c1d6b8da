#include "fast/visibility_integrand.h"

namespace vkd::fast {

VisibilityIntegrand::VisibilityIntegrand(const EmbreeScene& rays, const std::vector<Triangle>& triangles,
                                         const std::vector<ClippedPiece>& pieces, const KernelBox& k, const Vec3& x,
                                         const std::optional<Vec3>& y, const std::vector<Vec3>& ancestors)
    : rays_(rays), tris_(triangles), pieces_(pieces), k_(k), x_(x) {
  if (y) {
    views_.push_back(*y);
    for (const auto& a : ancestors) views_.push_back(a);
  }
  m_ = y ? 2 + ancestors.size() : 1;
  const std::size_t nv = views_.size();
  edge_on_.assign(pieces.size() * nv, 0);
  unoccluded_.assign(m_, 0.0);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Triangle& T = tris_[pieces[i].triangle];
    for (std::size_t v = 0; v < nv; ++v) edge_on_[i * nv + v] = plane_contains(T, views_[v]);
    unoccluded_[0] += pieces[i].factor;
    if (nv == 0) continue;
    const bool ey = edge_on_[i * nv];
    if (!ey) unoccluded_[1] += pieces[i].factor;
    for (std::size_t j = 1; j < nv; ++j)
      if (!ey && !edge_on_[i * nv + j]) unoccluded_[1 + j] += pieces[i].factor;
  }
}

void VisibilityIntegrand::eval(const SurfacePoint& s, double* out, const unsigned char* active) const {
  const double K = kernel_value(k_, {0, 0, 0}, s.local);
  const std::size_t M = m_, nv = views_.size();
  out[0] = K;
  out[M] = 1;
  out[2 * M] = K;
  if (M == 1) return;
  const Vec3 p = x_ + s.local;
  const std::size_t t = pieces_[s.piece].triangle;
  const unsigned char* eo = &edge_on_[s.piece * nv];
  // Visibility from y first; the ancestor factors need a_j only where y sees the point.
  const bool vy = !eo[0] && K > 0 && rays_.visible(views_[0], p, t);
  out[1] = vy ? K : 0;
  out[M + 1] = vy;
  out[2 * M + 1] = eo[0] ? 0 : K;
  for (std::size_t j = 1; j < nv; ++j) {
    if (active && !active[j - 1]) {
      out[1 + j] = out[M + 1 + j] = out[2 * M + 1 + j] = 0;
      continue;
    }
    const bool va = vy && !eo[j] && rays_.visible(views_[j], p, t);
    out[1 + j] = va ? K : 0;
    out[M + 1 + j] = va;
    out[2 * M + 1 + j] = (eo[0] || eo[j]) ? 0 : K;
  }
}

}  // namespace vkd::fast
