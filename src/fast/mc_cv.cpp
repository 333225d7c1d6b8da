// mc-cv: closed forms as control variates, and stratified samples where occlusion is possible.
// For factor f (observer, or ancestor j: visibility from y and a_j) on the pieces of B(x),
//   F_f = sum over regions of the integral of K Vis_f  +  integral of K (V_f - Vis_f),
// V_f the point-to-point visibility (Embree rays) and Vis_f a guess of it whose integral is
// known in closed form. The candidate occluders' shadows (shadow_regions.h: every view's, on
// every piece, in double precision) cut each shadowed piece into disjoint convex fragments
// labelled by the views they are hidden from: Vis_f = 1 on a fragment whose label misses f's
// views, 0 on one it meets (hidden); Vis_f = E_f (1 unless the piece is seen edge-on) on a piece
// without shadows. Pieces whose shadows are not computed (too many candidates or shadows, cast
// from near the apex, too many fragments) are "whole": Vis_f = E_f there too. The second
// integral is zero outside the shadows (up to rounding), so only the hidden fragments and the
// whole pieces (area A) are sampled: randomized QMC, R = 16 replicates of a rotated Hammersley
// set (rqmc.h) through the area-preserving map, estimate and stderr from the replicate means
// (R - 1 degrees of freedom). On a whole piece the residual is K (V_f - E_f), the occluded part.
// Unbiased for Embree's visibility whatever the fragments' rounding: the controls are integrals
// of known functions and the samples correct them wherever the rays disagree. Where the rays
// agree at every sample (the fragments are exact up to rounding, so almost always), the residual
// and the stderr are 0 and the estimate is the closed forms: its error is double rounding (about
// 1e-15 relative on ordinary geometry; more at grazing angles), not counted in the stderr. The
// visible fragments are summed directly (no difference of large closed forms: a factor much
// smaller than its box's keeps its relative accuracy). Without an observer nothing is sampled;
// `full` is closed form; areas the same with K = 1.
//
// With ancestor weights (EstimatorSettings::ancestor_weights: a render's VONOVANA, one ancestor
// per photon) the ancestors cast no shadows into the overlay ("lite"): Vis_j is the observer's
// guess (a_j taken to see all that y sees), and ancestor j's residual is sampled on what y is
// taken to see (its visible fragments, unshadowed and whole pieces: K (V_y V_aj - E_j)) with n_j
// points, the first n_j / R of each of R replicates of a rotated Halton sequence (whose prefixes
// are well spread): a pilot, then a budget shared by Neyman allocation (below), plus the hidden
// fragments' part from the observer's samples (rays to a_j only where y sees). The two sample
// sets are independent: their variances add. Unbiased up to the allocation's dependence on the
// pilot; with few samples and rare occlusion the replicates' spread can miss it (a zero or small
// stderr where the residual is a rare event: tests/fast/estimator_test.cpp checks the error bars
// at 256 samples without a budget, the mean alone with a pilot of 32 and a budget).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "fast/estimator.h"
#include "fast/rqmc.h"
#include "fast/sample_table.h"
#include "fast/shadow_regions.h"
#include "vkd/closed_form_fast.h"
#include "vkd/piece_finish.h"

namespace vkd::fast {

namespace {

// A sampled region: a fragment of a piece (hidden for the factors its views meet) or a whole piece.
struct Region {
  std::size_t piece = 0;
  bool fragment = false;
  std::vector<std::uint32_t> views;
  bool sliver = false;  ///< a fragment below 1e-13 of its piece's area: taken as hidden for every factor
};

// Regions to sample, and their rings for a SurfaceSampler (ring3 only).
struct Regions {
  std::vector<Region> list;
  std::vector<ClippedPiece> rings;
  void add(Region r, std::vector<Vec3> ring3) {
    ClippedPiece c;
    c.ring3 = std::move(ring3);
    rings.push_back(std::move(c));
    list.push_back(std::move(r));
  }
};

// The factors' columns (1: observer, 1 + j: view j, ancestor j - 1) against the pieces: E_f (the
// integrand's edge-on flags) and which fragments are hidden for f.
class Factors {
 public:
  explicit Factors(const VisibilityIntegrand& f) : f_(f) {}
  bool E(std::size_t piece, std::size_t col) const {
    return !f_.edge_on(piece, 0) && (col == 1 || !f_.edge_on(piece, col - 1));
  }
  bool hidden(const Region& r, std::size_t col) const {
    if (!r.fragment || !E(r.piece, col)) return false;
    return r.sliver || std::binary_search(r.views.begin(), r.views.end(), 0u) ||
           (col > 1 && std::binary_search(r.views.begin(), r.views.end(), std::uint32_t(col - 1)));
  }

 private:
  const VisibilityIntegrand& f_;
};

// The closed forms Vis_f (`known`, with its area) and the regions sampled for the residual: the
// hidden fragments and whole pieces, and (lite) what y is taken to see.
struct Plan {
  std::vector<double> known, known_area;
  Regions sampled, seen;
};

Plan make_plan(const std::vector<ClippedPiece>& pieces, const std::vector<PieceShadows>& shadows, const Factors& F,
               const KernelBox& k, std::size_t M, bool lite) {
  Plan plan;
  plan.known.assign(M, 0.0);
  plan.known_area.assign(M, 0.0);
  std::vector<ShadowFragment> frags;
  for (std::size_t i = 0; i < pieces.size() && M > 1; ++i) {
    const ClippedPiece& P = pieces[i];
    const bool whole = shadows[i].whole || (!shadows[i].rings.empty() && !shadow_overlay(P, shadows[i], frags));
    if (whole || shadows[i].rings.empty()) {  // Vis_f = E_f
      for (std::size_t col = 1; col < M; ++col)
        if (F.E(i, col)) plan.known[col] += P.factor, plan.known_area[col] += P.area;
      if (whole) plan.sampled.add({i, false, {}}, P.ring3);
      if (lite && F.E(i, 1)) plan.seen.add({i, false, {}}, P.ring3);
      continue;
    }
    for (auto& fr : frags) {
      Region r{i, true, std::move(fr.views)};
      bool any_hidden = false;
      PieceValues<double> pv{0, 0};
      const double sliver = 1e-13 * P.area;
      for (std::size_t col = 1; col < M; ++col) {
        if (!F.E(i, col)) continue;
        if (F.hidden(r, col)) {
          any_hidden = true;
          continue;
        }
        if (pv.area == 0) pv = fragment_closed_form(P, fr.ring, k);
        if (pv.area < sliver) {  // a gap between adjacent shadows, by rounding: taken as hidden
          r.sliver = true;
          any_hidden = true;
          continue;
        }
        plan.known[col] += pv.factor, plan.known_area[col] += pv.area;
      }
      const bool seen = lite && F.E(i, 1) && !F.hidden(r, 1);
      if (!seen && !any_hidden) continue;  // seen by every factor, and not sampled for the lite ones
      std::vector<Vec3> ring3;
      for (const auto& p : fr.ring) ring3.push_back(P.frame.lift(p));
      if (seen) plan.seen.add(r, ring3);
      if (any_hidden) plan.sampled.add(std::move(r), std::move(ring3));
    }
  }
  return plan;
}

// Sample rows: the integrand (width W) and the region the point was drawn in, row-major.
struct Rows {
  std::size_t W = 0;
  std::vector<double> v;
  Rows(std::size_t width, std::size_t rows) : W(width), v(rows * (width + 1), 0.0) {}
  double* row(std::size_t r) { return &v[r * (W + 1)]; }
  const double* row(std::size_t r) const { return &v[r * (W + 1)]; }
  std::size_t region(std::size_t r) const { return std::size_t(row(r)[W]); }
};

// Evaluates rows [0, count) in parallel: point_of(t, u1, u2, row index) gives row t's unit point
// and its row; `active(i, flags)` fills the ancestors cast at point i (null: all).
template <class PointOf, class Active>
void evaluate(Rows& rows, std::size_t count, const SurfaceSampler& sampler, const Regions& regions,
              const VisibilityIntegrand& f, std::size_t ancestors, const PointOf& point_of, const Active& active) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 32), [&](const tbb::blocked_range<std::size_t>& br) {
    std::vector<unsigned char> flags(ancestors);
    for (std::size_t t = br.begin(); t != br.end(); ++t) {
      double u1, u2;
      std::size_t r = 0;
      point_of(t, u1, u2, r);
      SurfacePoint p = sampler.map(u1, u2);
      const std::size_t region = p.piece;
      p.piece = regions.list[region].piece;
      double* out = rows.row(r);
      f.eval(p, out, active(t, region, flags) ? flags.data() : nullptr);
      out[rows.W] = double(region);
    }
  });
}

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
    const std::size_t M = f.factors(), na = ancestors.size();
    std::vector<Vec3> views;
    if (y) {
      views.push_back(*y);
      views.insert(views.end(), ancestors.begin(), ancestors.end());
    }
    const Factors F(f);
    // With ancestor weights the overlay holds the observer's shadows only, and every ancestor is
    // `lite`: sampled on what y sees, with its own count (below).
    const bool lite = M > 2 && !set.ancestor_weights.empty();
    if (lite && set.ancestor_weights.size() != na) throw std::invalid_argument("mc-cv: one weight per ancestor expected");
    const std::vector<PieceShadows> shadows = M > 1 ? piece_shadows(s, pieces, k, x, lite ? std::vector<Vec3>{*y} : views)
                                                    : std::vector<PieceShadows>(pieces.size());
    const Plan plan = make_plan(pieces, shadows, F, k, M, lite);
    auto is_lite = [&](std::size_t col) { return lite && col > 1; };

    // The residual on the hidden fragments and whole pieces: R replicates of n rotated Hammersley
    // points; lite ancestors cast rays on fragments only (their whole pieces are in `seen`).
    const SurfaceSampler sampler(plan.sampled.rings);
    const double A = sampler.area();
    const std::size_t R = std::min<std::size_t>(kReplicates, std::size_t(set.samples));
    const std::size_t n = std::size_t(set.samples) / R;
    const std::size_t rows = M > 1 && A > 0 ? R * n : 0;
    Rows tab(f.width(), rows);
    evaluate(
        tab, rows, sampler, plan.sampled, f, na,
        [&](std::size_t t, double& u1, double& u2, std::size_t& r) {
          rotated_hammersley(n, t / n, t % n, set.seed, q, u1, u2);
          r = t;
        },
        [&](std::size_t, std::size_t region, std::vector<unsigned char>& flags) {
          if (!lite || plan.sampled.list[region].fragment) return false;
          std::fill(flags.begin(), flags.end(), 0);
          return true;
        });
    // Its integral: K (V_f - Vis_f) (kernel) or V_f - Vis_f; Vis_f is 0 on a hidden fragment, E_f
    // on a whole piece (and 1 on a sampled fragment that f sees: one hidden for another factor).
    auto residual = [&](std::size_t col, bool kernel) {
      return scaled_mean(A, R, [&](std::size_t r) {
        double sum = 0;
        for (std::size_t i = r * n; i < (r + 1) * n; ++i) {
          const double* row = tab.row(i);
          const Region& reg = plan.sampled.list[tab.region(i)];
          if (is_lite(col) && !reg.fragment) continue;  // lite: an ancestor's whole pieces are in `seen`
          const bool vis = F.E(reg.piece, col) && !F.hidden(reg, col);
          sum += kernel ? row[col] - (vis ? row[2 * M + col] : 0.0) : row[M + col] - (vis ? 1.0 : 0.0);
        }
        return sum / double(n);
      });
    };

    // lite: ancestor j's residual K (V_y V_aj - E_j) on what y is taken to see, on the first m_j
    // points of each of R replicates of a rotated Halton sequence. Ancestor j's points per
    // replicate: a pilot m0 each, then the budget where it reduces the estimate's variance
    // sum_j w_j^2 var(F_j) / F_j^4 most: with var(F_j) = s_j^2 / n_j (s_j the per-sample spread),
    // n_j proportional to w_j s_j / F_j^2 minimizes it (Neyman allocation), from the pilot's F_j
    // and s_j (floored: s_j >= F_j / 10 where the pilot saw no spread, F_j >= F_y / 20), each
    // ancestor at most `samples`. The pilot decides the allocation, so the later points are not
    // independent of it: a bias of second order, where the pilot is unlucky.
    const SurfaceSampler seen_sampler(plan.seen.rings);
    const double A_seen = seen_sampler.area();
    const std::size_t m0 = std::max<std::size_t>(1, std::size_t(std::max(1, set.ancestor_pilot)) / R);
    const std::size_t m_cap = std::max(m0, n);
    std::vector<std::size_t> m(na, 0);
    if (lite && A_seen > 0) m.assign(na, m0);
    Rows tab_a(f.width(), lite && A_seen > 0 ? R * m_cap : 0);
    auto fill = [&](std::size_t from, std::size_t to) {  // points [from, to) of each replicate
      const std::size_t span = to - from;
      evaluate(
          tab_a, R * span, seen_sampler, plan.seen, f, na,
          [&](std::size_t t, double& u1, double& u2, std::size_t& r) {
            const std::size_t rep = t / span, i = from + t % span;
            rotated_halton(rep, i, set.seed, q, 4, u1, u2);
            r = rep * m_cap + i;
          },
          [&](std::size_t t, std::size_t, std::vector<unsigned char>& flags) {
            const std::size_t i = from + t % span;
            for (std::size_t j = 0; j < na; ++j) flags[j] = i < m[j];
            return true;
          });
    };
    auto residual_seen = [&](std::size_t col, bool kernel) {
      const std::size_t mj = m[col - 2];
      return scaled_mean(A_seen, R, [&](std::size_t r) {
        double sum = 0;
        for (std::size_t i = r * m_cap; i < r * m_cap + mj; ++i) {
          const double* row = tab_a.row(i);
          sum += kernel ? row[col] - row[2 * M + col] : row[M + col] - double(F.E(plan.seen.list[tab_a.region(i)].piece, col));
        }
        return sum / double(mj);
      });
    };
    if (lite && A_seen > 0) {
      fill(0, m0);
      const double Fy = plan.known[1] + (rows ? residual(1, true).value : 0.0);
      std::vector<double> score(na, 0.0);
      double score_sum = 0;
      for (std::size_t j = 0; j < na; ++j) {
        const Value d = residual_seen(2 + j, true);
        const double Fj = std::max(plan.known[2 + j] + d.value, Fy / 20);
        const double sj = std::max(d.stderr_ * std::sqrt(double(R * m0)), Fj / 10);
        score[j] = Fj > 0 ? std::max(0.0, set.ancestor_weights[j]) * sj / (Fj * Fj) : 0.0;
        score_sum += score[j];
      }
      const double budget = double(set.ancestor_budget < 0 ? 2 * set.samples : set.ancestor_budget) / double(R);
      std::size_t m_max = m0;
      if (score_sum > 0 && budget > 0)
        for (std::size_t j = 0; j < na; ++j) {
          m[j] = std::min(m_cap, m0 + std::size_t(std::ceil(budget * score[j] / score_sum)));
          m_max = std::max(m_max, m[j]);
        }
      if (m_max > m0) fill(m0, m_max);
    }

    auto total = [&](std::size_t col, bool kernel) {
      Value d = rows ? residual(col, kernel) : Value{};
      if (is_lite(col) && m[col - 2] > 0) {
        const Value da = residual_seen(col, kernel);  // independent samples: variances add
        d = {d.value + da.value, std::sqrt(d.stderr_ * d.stderr_ + da.stderr_ * da.stderr_)};
      }
      return d;
    };
    std::size_t drawn = rows;
    for (std::size_t j = 0; j < na; ++j) drawn += R * m[j];
    QueryEstimate e = new_estimate(pieces, drawn);
    e.full = {f.unoccluded(0), 0.0};
    auto value = [&](std::size_t col) {
      const Value d = total(col, true);
      return Value{plan.known[col] + d.value, d.stderr_};
    };
    auto area = [&](std::size_t table_col) {  // the integrand's column M + f of factor f
      const std::size_t col = table_col - M;
      return plan.known_area[col] + total(col, false).value;
    };
    finish_estimate(e, M, value, area, t0);
    return e;
  }
};

}  // namespace

std::unique_ptr<Estimator> make_mc_cv() { return std::make_unique<McCv>(); }

}  // namespace vkd::fast
