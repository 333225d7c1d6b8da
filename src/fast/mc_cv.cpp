// mc-cv: control variates from closed forms, and stratified samples where occlusion can happen.
// For factor f (observer, or ancestor j: visibility from y and a_j),
//   F_f = C_f - D_f,   D_f = integral over the pieces of K (E_f - V_f),
// C_f the closed-form factor of the pieces not seen edge-on (E_f = 1 there, else 0), V_f the
// point-to-point visibility (Embree rays). K (E_f - V_f) is zero outside the shadows of the
// candidate occluders (shadow_regions.h). Each piece's shadows, from every view, are overlaid in
// double precision into disjoint convex fragments labelled by the views they hide from; a
// fragment is hidden for f when f's views meet its label, so the second control is
//   G_f = sum of the closed-form K integrals of the fragments hidden for f,
// and D_f = G_f + integral over the fragments of K (E_f - V_f - H_f), H_f = 1 on the fragments
// hidden for f. Pieces whose shadows are not computed (too many, or cast from near the apex)
// are sampled whole, with H_f = 0 there (the residual is the occluded part itself). That last
// integral over the sampled regions (area A) is estimated by randomized QMC: R = 16 replicates
// of a rotated Hammersley set (rqmc.h) through the area-preserving map; estimate and stderr from
// the replicate means (R - 1 degrees of freedom). Unbiased for Embree's visibility whatever the
// fragments' rounding: the controls are integrals of known functions, and the samples correct
// wherever the rays disagree with them. Where they agree at every sample (the fragments are exact
// up to rounding, so almost always), the residual is 0 and so is the stderr: then the estimate is
// the closed forms, whose error is double rounding in the fragments (about 1e-15 relative on
// ordinary geometry; more where shadows are cast at grazing angles), which the stderr does not
// include. Without an observer, or where nothing can occlude, nothing is sampled. `full` is
// closed form; areas the same with K = 1.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>

#include "fast/estimator.h"
#include "fast/rqmc.h"
#include "fast/sample_table.h"
#include "fast/shadow_regions.h"
#include "vkd/piece_finish.h"

namespace vkd::fast {

namespace {

// A sampled region: a fragment of a piece (hidden for the factors its views meet) or a whole piece.
struct Region {
  std::size_t piece = 0;
  bool fragment = false;
  std::vector<std::uint32_t> views;
};

class McCv : public Estimator {
 public:
  static constexpr std::size_t kReplicates = 16;
  std::string name() const override { return "mc-cv"; }
  std::string sampler() const override {
    return "closed-form unoccluded factor and closed-form shadow fragments (double precision) as controls, randomized "
           "QMC (16 rotated Hammersley replicates) on the shadow fragments for the residual";
  }
  QueryEstimate estimate(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                         const std::vector<Vec3>& ancestors, std::uint64_t q, const EstimatorSettings& set) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ClippedPiece> pieces = box_pieces(s, k, x);
    const VisibilityIntegrand f(s.rays, s.triangles, pieces, k, x, y, ancestors);
    const std::size_t M = f.factors();
    std::vector<Vec3> views;
    if (y) {
      views.push_back(*y);
      views.insert(views.end(), ancestors.begin(), ancestors.end());
    }
    const std::size_t nv = views.size();
    // E_f per piece (the integrand's edge-on test); col >= 1: observer (1) or ancestor col - 2.
    std::vector<unsigned char> edge_on(pieces.size() * nv, 0);
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const Triangle& T = s.triangles[pieces[i].triangle];
      for (std::size_t v = 0; v < nv; ++v) edge_on[i * nv + v] = dot(cross(T[1] - T[0], T[2] - T[0]), views[v] - T[0]) == 0;
    }
    auto E = [&](std::size_t piece, std::size_t col) {
      return !edge_on[piece * nv] && (col == 1 || !edge_on[piece * nv + col - 1]);
    };
    auto hidden = [&](const Region& r, std::size_t col) {  // H_f on a region
      if (!r.fragment || !E(r.piece, col)) return false;
      return std::binary_search(r.views.begin(), r.views.end(), 0u) ||
             (col > 1 && std::binary_search(r.views.begin(), r.views.end(), std::uint32_t(col - 1)));
    };
    // The regions, and the fragments' closed forms (G_f and its area).
    std::vector<Region> regions;
    std::vector<ClippedPiece> rings;  // the regions as pieces for the sampler (ring3 only)
    std::vector<double> G(M, 0.0), G_area(M, 0.0);
    if (M > 1) {
      const std::vector<PieceShadows> shadows = piece_shadows(s, pieces, k, x, views);
      std::vector<ShadowFragment> frags;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        const ClippedPiece& P = pieces[i];
        bool whole = shadows[i].whole;
        if (!whole && !shadows[i].rings.empty()) whole = !shadow_overlay(P, shadows[i], frags);
        if (whole) {
          regions.push_back({i, false, {}});
          ClippedPiece c;
          c.ring3 = P.ring3;
          rings.push_back(std::move(c));
          continue;
        }
        if (shadows[i].rings.empty()) continue;
        auto to_u = [&](const Pt2<double>& p) {
          const auto L = P.frame.lift(p);
          return std::array<double, 3>{L[0] / k.h[0], L[1] / k.h[1], L[2] / k.h[2]};
        };
        const double elem = area_element(P.frame);
        for (auto& fr : frags) {
          RingIntegral<double> ri;
          add_ring(ri, fr.ring, fr.ring[0], to_u);
          const PieceValues<double> pv = finish_piece(ri, elem);
          Region r{i, true, std::move(fr.views)};
          for (std::size_t col = 1; col < M; ++col)
            if (hidden(r, col)) G[col] += pv.factor, G_area[col] += pv.area;
          ClippedPiece c;
          for (const auto& p : fr.ring) c.ring3.push_back(P.frame.lift(p));
          rings.push_back(std::move(c));
          regions.push_back(std::move(r));
        }
      }
    }
    const SurfaceSampler sampler(rings);
    const double A = sampler.area();
    const std::size_t R = std::min<std::size_t>(kReplicates, std::size_t(set.samples));
    const std::size_t n = std::size_t(set.samples) / R;
    const std::size_t rows = M > 1 && A > 0 ? R * n : 0;
    // Row: the integrand (width W), then the region the point was drawn in.
    const std::size_t W = f.width(), RW = W + 1;
    std::vector<double> tab(rows * RW, 0.0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 32), [&](const tbb::blocked_range<std::size_t>& br) {
      for (std::size_t row = br.begin(); row != br.end(); ++row) {
        double u1, u2;
        rotated_hammersley(n, row / n, row % n, set.seed, q, u1, u2);
        SurfacePoint p = sampler.map(u1, u2);
        const std::size_t region = p.piece;
        p.piece = regions[region].piece;
        double* out = &tab[row * RW];
        f.eval(p, out);
        out[W] = double(region);
      }
    });
    // The residual's integral over the regions, K (E_f - V_f - H_f) (kernel) or E_f - V_f - H_f.
    auto residual = [&](std::size_t col, bool kernel) {
      return scaled_mean(A, R, [&](std::size_t r) {
        double sum = 0;
        for (std::size_t i = r * n; i < (r + 1) * n; ++i) {
          const double* row = &tab[i * RW];
          const Region& reg = regions[std::size_t(row[W])];
          const double H = hidden(reg, col) ? 1.0 : 0.0;
          sum += kernel ? row[2 * M + col] - row[col] - H * row[0] : double(E(reg.piece, col)) - row[M + col] - H;
        }
        return sum / double(n);
      });
    };
    QueryEstimate e = new_estimate(pieces, rows);
    e.full = {f.unoccluded(0), 0.0};
    auto value = [&](std::size_t col) {
      const Value d = rows ? residual(col, true) : Value{};
      return Value{f.unoccluded(col) - G[col] - d.value, d.stderr_};
    };
    auto area = [&](std::size_t table_col) {  // the integrand's column M + f of factor f
      const std::size_t col = table_col - M;
      double a = 0;
      for (std::size_t i = 0; i < pieces.size(); ++i)
        if (E(i, col)) a += pieces[i].area;
      return a - G_area[col] - (rows ? residual(col, false).value : 0.0);
    };
    finish_estimate(e, M, value, area, t0);
    return e;
  }
};

}  // namespace

std::unique_ptr<Estimator> make_mc_cv() { return std::make_unique<McCv>(); }

}  // namespace vkd::fast
