// The exact reference: the query (receivers, the visibility of each receiver from the observer
// and the ancestors, in blocks, and the gathering of domains) and the public interface; the
// engine's steps are in the files that exact_engine.h lists. Every predicate is decided exactly: on exact rationals
// (mpq_class), by CGAL's filtered exact predicates on the double inputs, on lazy exact points
// (Epeck), or by the shadow arrangement's interval-then-rational predicates on identified points
// (winding_arrangement.h); vkd's own floating-point filters (exact_rational.h, candidate_traversal.h, the
// interval prefilter in shadows(), the interval stage of cover_check.cpp, whose signs fall back
// to rationals) only skip work that they prove unnecessary, and the kernel
// integrals' MPFR enclosures (exact_piece.h) are made exact wherever they do not decide a
// rounding. No epsilon appears. Exactness ends only when a SqrtSum is rounded for output (see
// exact_number.h) and when piece vertices are rounded to double for display.
#include "vkd/exact_domains.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "vkd/exact_engine.h"  // the engine: receivers, passes, arrangements (one file each)

namespace vkd {

namespace {

// The box B(x) in exact rationals: centre, corners and inverse half-widths.
struct ExactBox {
  Q3 x, lo, hi, invh;
  std::shared_ptr<const PieceBox> pieces;  // x and invh for the pieces' integrals (exact_piece.h)
  ExactBox(const KernelBox& k, const Vec3& xd) : x(q3(xd)) {
    for (int m = 0; m < 3; ++m) {
      Q h(k.h[m]);
      lo[m] = x[m] - h;
      hi[m] = x[m] + h;
      invh[m] = 1 / h;
    }
    pieces = std::make_shared<const PieceBox>(x, invh);
  }
};

// Receivers per block of the query's passes (ExactReference::query): the carried cover's reach
// and the receivers that share one candidate traversal (32 against 16: the pixel and centroid
// sets 4-7% faster, fewer traversals of the scene's tree).
constexpr std::size_t kCarryBlock = 32;

}  // namespace

ExactReference::Impl::Impl(const Scene& s) : scene(s) {
  for (const Triangle& t : s.triangles)
    for (const Vec3& p : t)
      for (int m = 0; m < 3; ++m) scene_extent[m] = std::max(scene_extent[m], std::fabs(p[m]));
  tris.reserve(s.triangles.size());
  for (const Triangle& t : s.triangles)
    tris.emplace_back(IK::Point_3(t[0][0], t[0][1], t[0][2]), IK::Point_3(t[1][0], t[1][1], t[1][2]),
                      IK::Point_3(t[2][0], t[2][1], t[2][2]));
  boxes.reserve(tris.size());
  for (const IK::Triangle_3& t : tris) boxes.push_back(t.bbox());
  tree.insert(tris.begin(), tris.end());
  tree.build();
}

bool ExactReference::Impl::blocks(std::size_t t, const IK::Point_3& v, const IK::Point_3& p) const {
  const IK::Triangle_3& T = tris[t];
  const auto o1 = CGAL::orientation(T[0], T[1], T[2], v);
  const auto o2 = CGAL::orientation(T[0], T[1], T[2], p);
  if (o1 == CGAL::COPLANAR || o2 == CGAL::COPLANAR || o1 == o2) return false;
  const auto s1 = CGAL::orientation(v, p, T[0], T[1]);
  const auto s2 = CGAL::orientation(v, p, T[1], T[2]);
  const auto s3 = CGAL::orientation(v, p, T[2], T[0]);
  const bool has_pos = s1 == CGAL::POSITIVE || s2 == CGAL::POSITIVE || s3 == CGAL::POSITIVE;
  const bool has_neg = s1 == CGAL::NEGATIVE || s2 == CGAL::NEGATIVE || s3 == CGAL::NEGATIVE;
  return !(has_pos && has_neg);
}

std::vector<double> rounded_factors(const ExactQueryResult& r) {
  std::vector<double> v{r.full.factor.to_double()};
  if (r.observer) {
    v.push_back(r.observer->factor.to_double());
    for (const auto& d : r.ancestors) v.push_back(d.factor.to_double());
  }
  return v;
}

ExactReference::ExactReference(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
ExactReference::~ExactReference() = default;
const Scene& ExactReference::scene() const { return impl_->scene; }

bool ExactReference::visible(const Vec3& v, const Vec3& p, const std::vector<std::size_t>& exclude) const {
  IK::Point_3 a(v[0], v[1], v[2]), b(p[0], p[1], p[2]);
  if (a == b) return true;
  IK::Segment_3 seg(a, b);
  std::vector<Primitive::Id> ids;
  impl_->tree.all_intersected_primitives(seg, std::back_inserter(ids));
  for (auto it : ids) {
    std::size_t t = std::size_t(it - impl_->tris.begin());
    if (std::find(exclude.begin(), exclude.end(), t) != exclude.end()) continue;
    if (!impl_->blocks(t, a, b)) continue;
    // Coplanar neighbours of an excluded triangle (the one an endpoint lies on) do not block
    // either: an endpoint rounded to double may sit a hair behind their common plane.
    const IK::Triangle_3& T = impl_->tris[t];
    bool neighbour = false;
    for (std::size_t e : exclude) {
      if (e >= impl_->tris.size()) continue;
      const IK::Triangle_3& E = impl_->tris[e];
      if (!E.is_degenerate() && CGAL::orientation(E[0], E[1], E[2], T[0]) == CGAL::COPLANAR &&
          CGAL::orientation(E[0], E[1], E[2], T[1]) == CGAL::COPLANAR &&
          CGAL::orientation(E[0], E[1], E[2], T[2]) == CGAL::COPLANAR) {
        neighbour = true;
        break;
      }
    }
    if (!neighbour) return false;
  }
  return true;
}

bool ExactReference::in_plane_of(std::size_t t, const Vec3& p) const {
  const IK::Triangle_3& T = impl_->tris.at(t);
  return !T.is_degenerate() && CGAL::orientation(T[0], T[1], T[2], IK::Point_3(p[0], p[1], p[2])) == CGAL::COPLANAR;
}

bool ExactReference::coplanar(std::size_t s, std::size_t t) const {
  const IK::Triangle_3 &S = impl_->tris.at(s), &T = impl_->tris.at(t);
  if (S.is_degenerate() || T.is_degenerate()) return false;
  for (int i = 0; i < 3; ++i)
    if (CGAL::orientation(T[0], T[1], T[2], S[i]) != CGAL::COPLANAR) return false;
  return true;
}

std::vector<std::size_t> ExactReference::triangles_containing(const Vec3& x) const {
  IK::Point_3 p(x[0], x[1], x[2]);
  std::vector<Primitive::Id> ids;
  impl_->tree.all_intersected_primitives(CGAL::Bbox_3(x[0], x[1], x[2], x[0], x[1], x[2]), std::back_inserter(ids));
  std::vector<std::size_t> out;
  for (auto it : ids) {
    std::size_t t = std::size_t(it - impl_->tris.begin());
    const IK::Triangle_3& T = impl_->tris[t];
    if (!T.is_degenerate() && T.has_on(p)) out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

SqrtSum ExactReference::tangent_factor(const KernelBox& k, const Vec3& xd, std::size_t t) const {
  PlaneFrame<Q> f;
  QTri tr = impl_->qtri(t);
  SqrtSum zero;
  if (!f.init(tr)) return zero;
  const ExactBox box(k, xd);
  const Q3 &lo = box.lo, &hi = box.hi;
  // The plane's part inside the box projects into the box's rectangle on axes i, j.
  QRing ring = f.clip_to_box({{lo[f.i], lo[f.j]}, {hi[f.i], lo[f.j]}, {hi[f.i], hi[f.j]}, {lo[f.i], hi[f.j]}}, lo, hi);
  if (ring.size() < 3) return zero;
  ring = simplify_ring(ring);
  if (ring.empty()) return zero;
  Domain d;
  impl_->integrate(std::make_shared<const PieceFrame>(f), {ring}, box.pieces, t, false, d);
  return d.factor;
}

ExactQueryResult ExactReference::query(const KernelBox& k, const Vec3& xd, const std::optional<Vec3>& yd,
                                       const std::vector<Vec3>& ancestors, const std::vector<PhotonProbe>& photons,
                                       const ExactOptions& opt) const {
  auto t0 = std::chrono::steady_clock::now();
  ExactQueryResult res;
  const ExactBox box(k, xd);
  const Q3 &lo = box.lo, &hi = box.hi;
  std::vector<Receiver> rs = impl_->receivers(lo, hi);
  WorkCounters work;
  for (auto& r : rs) {
    r.filters = opt.filters;
    r.work = &work;
  }
  tbb::parallel_for(std::size_t(0), rs.size(), [&](std::size_t i) {
    Receiver& r = rs[i];
    impl_->integrate(r.plane, {r.ring}, box.pieces, r.t, opt.keep_pieces, r.whole, opt.filters);
  });
  for (const auto& r : rs) append(res.full, r.whole);

  if (!yd) {
    res.skipped.push_back("observer: no observer given");
  } else {
    const Vec3 y = *yd;
    // Receivers are independent: their shadows and visible parts are computed in parallel (CGAL's
    // lazy exact numbers are thread-safe in 5.5), each into its own domain, and gathered in
    // receiver order, so that the result does not depend on the number of threads.
    const std::size_t nr = rs.size();
    std::vector<ShadowSet> sy(nr);
    std::vector<Domain> dy(nr), dh(opt.hidden ? nr : 0);
    std::vector<VisibleRegion> vr(ancestors.empty() || !opt.ancestors ? 0 : nr);  // D(y, x) on each, for the ancestors
    // Receivers in fixed blocks of consecutive scene order (neighbours, mostly), each block in
    // turn: what hid one is tried first on the next. The blocks do not depend on the thread count.
    // A block's passes from one viewpoint share their candidates (block_candidates), found by one
    // traversal when the first pass of the block asks for them.
    struct Block {
      std::size_t begin, end;
      const Vec3& v;
      std::vector<std::size_t> carry;
      std::optional<CandidatePool> pool;
    };
    // With three blocks or more, one traversal of the scene's tree finds the candidates of all
    // receivers from the viewpoint, and each block filters those (the pixel and centroid sets:
    // 3-4% faster than a traversal per block). A triangle that this pool leaves out certainly
    // misses conv(v, B) for the box B of all receivers, hence of any block's: it casts nothing.
    const std::size_t nb = (nr + kCarryBlock - 1) / kCarryBlock;
    const bool one_pool = nb >= 3;
    std::optional<CandidatePool> query_pool;
    auto blocks = [&](const Vec3& v, auto&& body) {
      if (one_pool) query_pool = impl_->block_candidates(rs, 0, nr, v);
      tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
        Block blk{b * kCarryBlock, std::min(nr, (b + 1) * kCarryBlock), v, {}, {}};
        for (std::size_t i = blk.begin; i < blk.end; ++i) body(i, blk);
      });
    };
    auto pass = [&](std::size_t i, Block& blk, const std::vector<IV2>* within = nullptr) {
      // A block of one receiver (a query with one) shares nothing: the pass's own traversal, pruned
      // by its own pyramid, is cheaper than the block's followed by the pass's filter.
      if (blk.end - blk.begin == 1) return impl_->shadows(rs[i], blk.v, nullptr, &blk.carry, nullptr, within);
      if (!blk.pool) blk.pool = impl_->block_candidates(rs, blk.begin, blk.end, blk.v, one_pool ? &*query_pool : nullptr);
      return impl_->shadows(rs[i], blk.v, nullptr, &blk.carry, &*blk.pool, within);
    };
    blocks(y, [&](std::size_t i, Block& blk) {
      sy[i] = pass(i, blk);
      impl_->split_receiver(rs[i], {&sy[i]}, box.pieces, opt.keep_pieces, &dy[i], opt.hidden ? &dh[i] : nullptr, nullptr,
                            vr.empty() ? nullptr : &vr[i]);
    });
    auto gather = [](const std::vector<Domain>& parts, Domain& d) {
      for (const auto& p : parts) append(d, p);
    };
    res.observer.emplace();
    gather(dy, *res.observer);
    if (opt.hidden) {
      res.hidden.emplace();
      gather(dh, *res.hidden);
    }
    const bool any_y = std::any_of(sy.begin(), sy.end(), [](const ShadowSet& s) { return s.any; });
    if (!any_y) res.skipped.push_back("observer_visibility: no occluder meets the pyramid of any receiver");
    if (ancestors.empty()) res.skipped.push_back("ancestors: none given");
    else if (!opt.ancestors) res.skipped.push_back("ancestors: not asked for");
    else {
      for (std::size_t j = 0; j < ancestors.size(); ++j) {
        const Vec3& a = ancestors[j];
        // V(y, x, a) on each receiver: what neither y's nor a's shadows cover.
        std::vector<Domain> da(nr);
        std::vector<char> shadowed(nr, 0);
        std::vector<std::vector<std::size_t>> dropped(nr);
        blocks(a, [&](std::size_t i, Block& blk) {
          if (sy[i].hides_all || dy[i].area.is_zero()) return;  // y sees nothing of it
          // Only a's shadows on what y sees count: those that miss its box are left out.
          const std::vector<IV2> within = vr[i].valid ? box_around(vr[i]) : std::vector<IV2>{};
          ShadowSet sa = pass(i, blk, within.empty() ? nullptr : &within);
          shadowed[i] = sa.any;
          dropped[i] = std::move(sa.dropped);
          if (sa.hides_all) return;
          if (sa.no_edges()) da[i] = dy[i];  // a sees all of it: V(y, x, a) is D(y, x) there
          else if (vr[i].valid)  // a's shadows on y's visible region (its boundary, not y's shadows)
            impl_->split_receiver(rs[i], {&sa}, box.pieces, opt.keep_pieces, &da[i], nullptr, &vr[i]);
          else  // y sees all of the receiver
            impl_->split_receiver(rs[i], {&sa}, box.pieces, opt.keep_pieces, &da[i], nullptr);
        });
        Domain d;
        gather(da, d);
        // Whether a casts on some receiver's cover at all (the note below): the candidates left
        // out unprojected are decided now, exactly, only when nothing else did cast.
        bool cast = std::find(shadowed.begin(), shadowed.end(), 1) != shadowed.end();
        for (std::size_t i = 0; i < nr && !cast; ++i)
          if (!dropped[i].empty()) cast = impl_->shadows(rs[i], a, &dropped[i]).any;
        if (!cast)
          res.skipped.push_back("ancestor_visibility[" + std::to_string(j) + "]: no occluder meets the pyramid of any receiver");
        res.ancestors.push_back(std::move(d));
      }
    }
    for (const auto& ph : photons)
      res.photons.push_back({visible(*yd, ph.p), visible(ph.ancestor, xd)});
  }
  res.stats = {rs.size(), work.passes, work.candidates, work.shadows, work.arrangements, work.curves, work.edges};
  res.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace vkd
