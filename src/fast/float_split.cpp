#include "fast/float_split.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "fast/shadow_regions.h"
#include "fast/triangle_bvh.h"
#include "vkd/split_visibility.h"

namespace vkd::fast {

namespace {

// The failure checks of a finished estimate.
void check(const QueryEstimate& e, std::vector<std::string>& failures) {
  auto bad = [](double v) { return !std::isfinite(v); };
  bool nan = bad(e.full.value) || (e.observer && bad(e.observer->value));
  bool neg = e.full.value < 0 || (e.observer && e.observer->value < 0);
  for (const auto& a : e.ancestors) nan = nan || bad(a.value), neg = neg || a.value < 0;
  if (nan) failures.push_back("nan");
  if (neg) failures.push_back("negative");
  if (e.observer && e.observer->value > e.full.value) failures.push_back("observer > full");
  for (const auto& a : e.ancestors)
    if (e.observer && a.value > e.observer->value) {
      failures.push_back("ancestor > observer");
      break;
    }
}

}  // namespace

FloatSplitEstimate float_split(const FastScene& s, const KernelBox& k, const Vec3& x, const std::optional<Vec3>& y,
                               const std::vector<Vec3>& ancestors) {
  const auto t0 = std::chrono::steady_clock::now();
  FloatSplitEstimate out;
  QueryEstimate& e = out.estimate;
  try {
    const std::vector<ClippedPiece> pieces = box_pieces(s, k, x, true);
    out.full_pieces = pieces.size();
    for (const auto& p : pieces) e.full.value += p.factor, e.area_full += p.area;
    if (y) {
      std::unique_ptr<TriangleBvh> own;
      if (!s.bvh) own = std::make_unique<TriangleBvh>(s.triangles);
      ShadowOptions opt;
      opt.bvh = s.bvh ? s.bvh : own.get();
      opt.max_per_piece = std::numeric_limits<std::size_t>::max();
      opt.coplanar_tol = 1e-12;
      opt.degenerate_unshadowed = true;
      std::vector<Vec3> views{*y};
      views.insert(views.end(), ancestors.begin(), ancestors.end());
      const std::size_t nv = views.size();
      // The observer's shadows first: a piece they close (every fragment hidden from the observer
      // or a sliver, shadow_overlay's stop_at_view0) is in no domain but where the observer sees
      // it, so the ancestors' shadows are not cast on it (the overlay would not apply them).
      const std::size_t none = std::numeric_limits<std::size_t>::max();
      std::vector<PieceShadows> shadows(pieces.size());
      add_view_shadows(s, pieces, k, x, views, 0, {}, opt, shadows);
      // Largest shadow first on each piece: what it closes is never split again by the rest
      // (stop_at_view0), so the overlay splits fewer fragments. The order changes the fragments
      // only within rounding, not the domain.
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        PieceShadows& sh = shadows[i];
        if (sh.whole || sh.rings.size() < 2) continue;
        std::vector<std::pair<double, std::size_t>> by_area;
        for (std::size_t r = 0; r < sh.rings.size(); ++r) {
          std::vector<Pt2<double>> S;
          for (const Vec3& q : sh.rings[r]) S.push_back(pieces[i].frame.project(q));
          by_area.emplace_back(-std::fabs(ring_area2(S)), r);
        }
        std::stable_sort(by_area.begin(), by_area.end());
        std::vector<std::vector<Vec3>> rings;
        std::vector<std::uint32_t> view;
        for (const auto& [a, r] : by_area) rings.push_back(std::move(sh.rings[r])), view.push_back(sh.view[r]);
        sh.rings = std::move(rings), sh.view = std::move(view);
      }
      std::vector<char> closed(pieces.size(), 0);
      std::vector<std::vector<ShadowFragment>> frags0(pieces.size());  // the observer's overlay
      std::vector<std::size_t> rings0(pieces.size(), 0);               // of that many rings
      if (nv > 1)
        for (std::size_t i = 0; i < pieces.size(); ++i) {
          if (shadows[i].whole || shadows[i].rings.empty()) continue;
          bool all_closed = false;
          if (!shadow_overlay(pieces[i], shadows[i], frags0[i], none, none, true, 0, &all_closed))
            throw std::logic_error("shadow_overlay refused with no budget");
          closed[i] = all_closed;
          rings0[i] = shadows[i].rings.size();
        }
      for (std::size_t w = 1; w < nv; ++w) add_view_shadows(s, pieces, k, x, views, w, closed, opt, shadows);
      drop_whole_rings(shadows);
      // Column 0: the observer (view 0); column j: ancestor j (views 0 and j).
      std::vector<double> F(nv, 0.0), A(nv, 0.0);
      std::vector<ShadowFragment> frags;
      std::vector<char> sees(nv), hid(nv);
      std::vector<double> pf(nv), pa(nv);
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        const ClippedPiece& P = pieces[i];
        const Triangle& T = s.triangles[P.triangle];
        if (plane_contains(T, views[0])) continue;  // seen edge-on by the observer: in no domain
        for (std::size_t w = 0; w < nv; ++w) sees[w] = w == 0 || !plane_contains(T, views[w]);
        const PieceShadows& sh = shadows[i];
        if (sh.whole) out.failures.push_back("apex: a shadow cast from the viewpoint's level on piece " + std::to_string(i));
        if (sh.whole || sh.rings.empty()) {
          for (std::size_t w = 0; w < nv; ++w)
            if (sees[w]) F[w] += P.factor, A[w] += P.area;
          ++out.pieces;
          continue;
        }
        // On from the observer's overlay (the ancestors' rings follow the observer's).
        frags = std::move(frags0[i]);
        if (!closed[i] && !shadow_overlay(P, sh, frags, none, none, true, rings0[i]))
          throw std::logic_error("shadow_overlay refused with no budget");
        // Per view: the visible fragments' closed forms, and whether any fragment is hidden. A
        // sliver (below 1e-13 of the piece's area, or thinner than 1e-10 of the piece's extent:
        // twice its area over its own extent) is a gap of rounding width between adjacent shadows,
        // not a visible part: taken as hidden. A view that has nothing of the piece
        // hidden but slivers takes the piece's own closed form (as `full` does: a factor then
        // never exceeds another by rounding).
        const double piece_area2 = ring_area2(P.ring), piece_extent = extent(P.ring);
        std::fill(pf.begin(), pf.end(), 0.0), std::fill(pa.begin(), pa.end(), 0.0), std::fill(hid.begin(), hid.end(), 0);
        for (const ShadowFragment& f : frags) {
          const bool sliver = is_sliver(f.ring, piece_area2, piece_extent);
          bool used = false;
          PieceValues<double> v{0, 0};
          for (std::size_t w = 0; w < nv; ++w) {
            if (!sees[w]) continue;
            const bool hidden = std::binary_search(f.views.begin(), f.views.end(), 0u) ||
                                std::binary_search(f.views.begin(), f.views.end(), std::uint32_t(w));
            if (hidden && !sliver) hid[w] = 1;
            if (hidden || sliver) continue;
            if (!used) v = fragment_closed_form(P, f.ring, k), used = true, ++out.pieces;
            pf[w] += v.factor, pa[w] += v.area;
          }
        }
        for (std::size_t w = 0; w < nv; ++w)
          if (sees[w]) F[w] += hid[w] ? pf[w] : P.factor, A[w] += hid[w] ? pa[w] : P.area;
      }
      e.observer = Value{F[0], 0};
      e.area_observer = A[0];
      for (std::size_t j = 1; j < nv; ++j) {
        e.ancestors.push_back({F[j], 0});
        e.area_ancestors.push_back(A[j]);
      }
    }
    check(e, out.failures);
  } catch (const std::exception& ex) {
    out.failures.push_back(std::string("exception: ") + ex.what());
    e.full.value = NAN;
    if (y) {
      e.observer = Value{NAN, 0};
      e.ancestors.assign(ancestors.size(), Value{NAN, 0});
      e.area_observer = NAN;
      e.area_ancestors.assign(ancestors.size(), NAN);
    }
  }
  e.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace vkd::fast
