// The filtered arrangement of winding curves (reference/vkd/winding_arrangement.h) against the
// plain exact one: CGAL's own segment traits on Epeck (every predicate on lazy exact points, no
// identities, no vkd filter), the same labelling and merging. Arrangements are unique, so both must
// give the same faces, vertex for vertex. The scenes are near-degenerate on purpose: grid points
// with non-dyadic coordinates (k/3, k/7: intervals of positive width), the same point as distinct
// objects (one of them a lazy line intersection), points within an ulp of others, shared edges in opposite directions, collinear
// overlaps, T-junctions and three segments through one point.
#include "vkd/winding_arrangement.h"  // first: its kernel header picks CGAL's exact number type

#include <catch2/catch.hpp>

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include <algorithm>
#include <random>
#include <sstream>

using namespace vkd;
using namespace vkd::exact_detail;
using EK = cgal::ExactKernel;
using Q = mpq_class;

namespace {

struct WindingSum {
  Winding operator()(const Winding& a, const Winding& b) const { return a + b; }
};
using PlainTraits = CGAL::Arr_curve_data_traits_2<CGAL::Arr_segment_traits_2<EK>, Winding, WindingSum>;
using PlainArr = CGAL::Arrangement_2<PlainTraits, CGAL::Arr_face_extended_dcel<PlainTraits, FaceLabel>>;

using Ring = std::vector<QP2>;
struct Face {
  Region region;
  std::vector<Ring> outer, holes;
  bool operator<(const Face& o) const {
    return std::tie(region, outer, holes) < std::tie(o.region, o.outer, o.holes);
  }
  bool operator==(const Face& o) const { return region == o.region && outer == o.outer && holes == o.holes; }
};
// A ring from its smallest point on (orientation kept); a face's holes sorted.
Ring canonical(Ring r) {
  std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
  return r;
}
void canonical(Face& f) {
  for (auto& r : f.outer) r = canonical(r);
  for (auto& r : f.holes) r = canonical(r);
  std::sort(f.holes.begin(), f.holes.end());
}
QP2 q2(const EP2& p) {
  const auto& e = CGAL::exact(p);
  return {Q(e.x()), Q(e.y())};
}

// The plain exact path: CGAL's segment traits, the labelling of winding_faces (breadth-first from
// the unbounded face), the same merging.
std::vector<Face> plain_faces(const std::vector<WCurve>& in, std::size_t& edges) {
  std::vector<PlainTraits::X_monotone_curve_2> cs;
  for (const WCurve& c : in) {
    const CGAL::Comparison_result k = CGAL::compare_xy(c.a, c.b);
    if (k == CGAL::EQUAL) continue;
    const Winding w = k == CGAL::SMALLER ? c.w : -c.w;
    cs.emplace_back(EK::Segment_2(c.a, c.b), w);
  }
  PlainArr arr;
  CGAL::insert(arr, cs.begin(), cs.end());
  edges = arr.number_of_edges();
  std::vector<PlainArr::Face_handle> queue{arr.unbounded_face()};
  arr.unbounded_face()->data().region = Region::Outside;
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    PlainArr::Face_handle f = queue[qi];
    auto visit = [&](PlainArr::Ccb_halfedge_circulator c) {
      const auto first = c;
      do {
        PlainArr::Face_handle g = c->twin()->face();
        if (g->data().region != Region::Unset) continue;
        const Winding& w = c->curve().data();
        const int s = c->direction() == CGAL::ARR_LEFT_TO_RIGHT ? -1 : 1;
        g->data().shadow = f->data().shadow + s * w.shadow;
        g->data().receiver = f->data().receiver + s * w.receiver;
        g->data().region = g->data().receiver == 0 ? Region::Outside : g->data().shadow == 0 ? Region::Visible : Region::Hidden;
        queue.push_back(g);
      } while (++c != first);
    };
    for (auto c = f->outer_ccbs_begin(); c != f->outer_ccbs_end(); ++c) visit(*c);
    for (auto c = f->inner_ccbs_begin(); c != f->inner_ccbs_end(); ++c) visit(*c);
  }
  std::vector<PlainArr::Halfedge_handle> merge;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    if (e->face()->data().region == e->twin()->face()->data().region) merge.push_back(e);
  for (auto e : merge) arr.remove_edge(e);
  std::vector<Face> out;
  auto ring = [](PlainArr::Ccb_halfedge_const_circulator c) {
    Ring r;
    const auto first = c;
    do r.push_back(q2(c->source()->point()));
    while (++c != first);
    return r;
  };
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded()) continue;
    Face F{f->data().region, {}, {}};
    for (auto c = f->outer_ccbs_begin(); c != f->outer_ccbs_end(); ++c) F.outer.push_back(ring(*c));
    for (auto c = f->inner_ccbs_begin(); c != f->inner_ccbs_end(); ++c) F.holes.push_back(ring(*c));
    canonical(F);
    out.push_back(std::move(F));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t g_enclosures_checked = 0;  // ring vertices whose enclosures filtered_faces checked

// `objects_first`: every ring vertex's object (WindingContext::object) is built before its exact
// value is asked for, so that crossings not yet evaluated are lazy recipe points whose exact
// value is then computed through the object.
std::vector<Face> filtered_faces(const std::vector<WCurve>& in, std::size_t& edges, std::size_t* exact_evaluations = nullptr,
                                 bool objects_first = false, const std::optional<WindingSeed>& seed = std::nullopt) {
  WindingFaces wf;
  winding_faces(in, wf, seed);
  edges = wf.edges;
  if (exact_evaluations) *exact_evaluations = wf.points.exact_evaluations();  // the sweep's, before the output's
  if (objects_first)
    for (const WindingFace& f : wf.faces) {
      for (const auto& r : f.outer)
        for (int i : r) wf.points.object(i);
      for (const auto& r : f.holes)
        for (int i : r) wf.points.object(i);
    }
  // Every ring vertex's double-double enclosure (WindingContext::enclosure: from its object's
  // recipe or its segments' line points, without its rational where it can) holds its exact value.
  std::vector<std::pair<int, DDP2>> enclosures;
  for (const WindingFace& f : wf.faces)
    for (const auto* rs : {&f.outer, &f.holes})
      for (const auto& r : *rs)
        for (int i : r) enclosures.emplace_back(i, wf.points.enclosure(i));
  for (const auto& [i, e] : enclosures) {
    const QP2& q = wf.points.exact(i);
    for (int m = 0; m < 2; ++m) {
      const Q mid = Q(e[m].mid().hi) + Q(e[m].mid().lo), rad(e[m].rad());
      CAPTURE(i, m, q[m].get_str(), e[m].mid().hi, e[m].rad());
      REQUIRE(mid - rad <= q[m]);
      REQUIRE(q[m] <= mid + rad);
    }
  }
  g_enclosures_checked += enclosures.size();
  std::vector<Face> out;
  for (const WindingFace& f : wf.faces) {
    Face F{f.region, {}, {}};
    for (const auto& r : f.outer) {
      Ring q;
      for (int i : r) q.push_back(wf.points.exact(i));
      F.outer.push_back(q);
    }
    for (const auto& r : f.holes) {
      Ring q;
      for (int i : r) q.push_back(wf.points.exact(i));
      F.holes.push_back(q);
    }
    canonical(F);
    out.push_back(std::move(F));
  }
  std::sort(out.begin(), out.end());
  return out;
}

Q rat(int i, int d) {
  Q q(i, d);
  q.canonicalize();
  return q;
}

std::string describe(const std::vector<Face>& fs) {
  std::ostringstream os;
  for (const Face& f : fs) {
    os << int(f.region) << ":";
    for (const auto& r : f.outer) {
      os << " [";
      for (const auto& p : r) os << " (" << p[0] << " " << p[1] << ")";
      os << " ]";
    }
    for (const auto& r : f.holes) {
      os << " hole [";
      for (const auto& p : r) os << " (" << p[0] << " " << p[1] << ")";
      os << " ]";
    }
    os << "\n";
  }
  return os.str();
}

Q area2(const Ring& r) {
  Q s = 0;
  for (std::size_t k = 0; k < r.size(); ++k) s += r[k][0] * r[(k + 1) % r.size()][1] - r[k][1] * r[(k + 1) % r.size()][0];
  return s;
}

// A random near-degenerate scene: a receiver polygon (a grid rectangle, winding receiver 1) and
// shadow triangles (counter-clockwise, winding shadow 1) on the grid k / den, k in [0, 8]; some
// triangles share an edge of an earlier one (the same point objects, in the opposite direction),
// some points are a second object for an existing value (given as a rational, or as the lazy
// intersection of two grid lines through it), some are the intersection of two grid segments.
std::vector<WCurve> random_scene(std::mt19937_64& g, std::string& text, bool pieces = false) {
  const int den = std::array<int, 3>{1, 3, 7}[g() % 3];
  std::uniform_int_distribution<int> K(0, 8);
  std::map<std::pair<int, int>, EP2> pool;
  auto grid = [&](int i, int j) -> EP2 {
    const EP2 p(EK::FT(rat(i, den)), EK::FT(rat(j, den)));
    if (g() % 4 == 0) {  // a second object for the value: the crossing of the lines x = i and y = j as built lazily
      const EP2 a(EK::FT(rat(i, den)), EK::FT(rat(j - 1, den))), b(EK::FT(rat(i, den)), EK::FT(rat(j + 2, den)));
      const EP2 c(EK::FT(rat(i - 3, den)), EK::FT(rat(j, den))), d(EK::FT(rat(i + 1, den)), EK::FT(rat(j, den)));
      const auto x = CGAL::intersection(EK::Line_2(a, b), EK::Line_2(c, d));
      return *boost::get<EP2>(&*x);
    }
    if (g() % 8 == 0) {  // a point within an ulp of the grid point, not on it: intervals overlap, values differ
      Q e(1);
      e /= Q(mpz_class(1) << 60);
      const int sx = int(g() % 3) - 1, sy = int(g() % 3) - 1;
      return EP2(EK::FT(rat(i, den) + sx * e), EK::FT(rat(j, den) + sy * e));
    }
    if (g() % 3 == 0) return p;  // a fresh object
    return pool.emplace(std::make_pair(i, j), p).first->second;
  };
  auto pick = [&]() -> EP2 {
    if (g() % 6 == 0) {  // the crossing of two grid segments (rational, not on the grid)
      for (int t = 0; t < 8; ++t) {
        const EP2 a = grid(K(g), K(g)), b = grid(K(g), K(g)), c = grid(K(g), K(g)), d = grid(K(g), K(g));
        const auto x = CGAL::intersection(EK::Segment_2(a, b), EK::Segment_2(c, d));
        if (x)
          if (const EP2* p = boost::get<EP2>(&*x)) return *p;
      }
    }
    return grid(K(g), K(g));
  };
  std::vector<WCurve> cs;
  std::ostringstream os;
  auto add = [&](const EP2& a, const EP2& b, Winding w) {
    cs.push_back({a, b, w, std::nullopt, std::nullopt});
    os << "(" << CGAL::exact(a) << ")->(" << CGAL::exact(b) << ") w " << w.shadow << "," << w.receiver << "\n";
  };
  int x0 = K(g) % 4, y0 = K(g) % 4, x1 = 4 + K(g) % 5, y1 = 4 + K(g) % 5;
  const std::vector<EP2> rec{grid(x0, y0), grid(x1, y0), grid(x1, y1), grid(x0, y1)};
  for (std::size_t k = 0; k < rec.size(); ++k) add(rec[k], rec[(k + 1) % rec.size()], {0, 1});
  std::vector<std::array<EP2, 3>> tris;
  const int n = 1 + int(g() % 7);
  for (int t = 0; t < n; ++t) {
    std::array<EP2, 3> T;
    if (!tris.empty() && g() % 2) {  // across an edge of an earlier triangle
      const auto& U = tris[g() % tris.size()];
      const int e = int(g() % 3);
      T = {U[(e + 1) % 3], U[e], pick()};
    } else {
      T = {pick(), pick(), pick()};
    }
    const CGAL::Orientation o = CGAL::orientation(T[0], T[1], T[2]);
    if (o == CGAL::COLLINEAR) continue;
    if (o == CGAL::CLOCKWISE) std::swap(T[1], T[2]);
    tris.push_back(T);
    for (int k = 0; k < 3; ++k) add(T[std::size_t(k)], T[std::size_t((k + 1) % 3)], {1, 0});
  }
  if (g() % 3 == 0) {  // a segment along the receiver's bottom edge line (collinear overlap)
    add(grid(K(g), y0), grid(K(g), y0), {1, 0});
  }
  if (pieces && g() % 2 == 0) {
    // Some shadow curves (the receiver's four stay first and whole) in pieces that know their line (WCurve::on_line, as the engine's clipped rings
    // and regions): a piece's ends are a rational point of the curve and one of its ends, and the
    // line is given by the curve's ends or by two points beyond them on it (the plain arrangement
    // ignores on_line; its faces then have the cut points as vertices too).
    std::vector<WCurve> split;
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const WCurve& c = cs[k];
      if (k < 4 || g() % 3 != 0) {
        split.push_back(c);
        continue;
      }
      const QP2 a = q2(c.a), b = q2(c.b);
      auto at = [&](const Q& t) { return EP2(EK::FT(a[0] + t * (b[0] - a[0])), EK::FT(a[1] + t * (b[1] - a[1]))); };
      const EP2 m = at(rat(1 + int(g() % 5), 7));
      const std::pair<EP2, EP2> line = g() % 2 ? std::make_pair(c.a, c.b) : std::make_pair(at(rat(-2, 3)), at(rat(5, 2)));
      split.push_back({c.a, m, c.w, std::nullopt, line});
      split.push_back({m, c.b, c.w, std::nullopt, line});
      os << "split (" << CGAL::exact(c.a) << ")->(" << CGAL::exact(c.b) << ") at (" << CGAL::exact(m) << ")\n";
    }
    cs = std::move(split);
  }
  text = os.str();
  return cs;
}

}  // namespace

TEST_CASE("winding arrangement: the filtered faces equal the plain exact arrangement's on near-degenerate scenes",
          "[reference][arrangement]") {
  std::mt19937_64 g(20261218);
  std::size_t compared = 0, with_fallback = 0, nonempty = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string text;
    const std::vector<WCurve> cs = random_scene(g, text, true);
    CAPTURE(trial, text);
    std::size_t e1 = 0, e2 = 0, ex = 0;
    const std::vector<Face> plain = plain_faces(cs, e1);
    const std::vector<Face> filtered = filtered_faces(cs, e2, &ex, trial % 2 == 1);
    REQUIRE(e1 == e2);
    CAPTURE(describe(plain), describe(filtered));
    REQUIRE(plain.size() == filtered.size());
    for (std::size_t k = 0; k < plain.size(); ++k) REQUIRE(plain[k] == filtered[k]);
    // The visible and hidden faces tile the receiver rectangle (its area, independently).
    Q inside = 0;
    for (const Face& f : filtered)
      if (f.region != Region::Outside) {
        for (const auto& r : f.outer) inside += area2(r);
        for (const auto& r : f.holes) inside += area2(r);
      }
    Ring rect;
    for (std::size_t k = 0; k < 4; ++k) rect.push_back(q2(cs[k].a));  // the first four curves: the receiver's edges
    REQUIRE(inside == area2(rect));
    ++compared;
    with_fallback += ex > 0;
    nonempty += filtered.size() > 1;
  }
  INFO("scenes " << compared << ", with exact fallbacks " << with_fallback);
  CHECK(compared == 400);
  CHECK(nonempty > 200);
  CHECK(with_fallback > 50);  // the scenes do exercise the exact fallbacks
  CHECK(g_enclosures_checked > 2000);
}

// The seeded labelling (WindingSeed: shadow windings from a point of known winding, by a walk that
// stays inside the fence: the receiver rectangle, or a wider rectangle of its own curves) with the
// shadow curves that lie wholly on the far side of one of the fence's edge lines left out and the
// others trimmed to a wider rectangle: the same faces inside the receiver as the plain
// arrangement of every curve. The seed's winding is counted independently, by the crossings of a
// ray (exact rationals).
TEST_CASE("winding arrangement: a seed inside the receiver, the curves that miss it left out, gives the plain faces inside",
          "[reference][arrangement]") {
  std::mt19937_64 g(20261219);
  std::size_t compared = 0, dropped_some = 0, hidden_seeds = 0, trimmed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text;
    std::vector<WCurve> cs = random_scene(g, text);
    if ((cs.size() - 4) % 3 != 0) continue;  // a lone segment (not a closed shadow): no winding to count
    CAPTURE(trial, text);
    Ring rect;
    for (std::size_t k = 0; k < 4; ++k) rect.push_back(q2(cs[k].a));
    // The fence: the receiver rectangle itself, or (every other trial, as on an earlier region) a
    // rectangle an eighth wider on each side, of its own curves.
    const bool own_fence = trial % 2 == 0;
    const double grow = own_fence ? 0 : 0.125;
    const Q x0 = rect[0][0] - grow, y0 = rect[0][1] - grow, x1 = rect[2][0] + grow, y1 = rect[2][1] + grow;
    // A seed strictly inside the fence, on no curve's line.
    auto orient = [](const QP2& a, const QP2& b, const QP2& c) {
      return sgn((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    };
    std::optional<QP2> seed;
    for (int t = 0; t < 50 && !seed; ++t) {
      const Q u = rat(1 + int(g() % 95), 97), v = rat(1 + int(g() % 95), 97);
      const QP2 c{x0 + (x1 - x0) * u, y0 + (y1 - y0) * v};
      bool on = false;
      for (std::size_t k = own_fence ? 4 : 0; k < cs.size() && !on; ++k) on = orient(q2(cs[k].a), q2(cs[k].b), c) == 0;
      if (!on) seed = c;
    }
    if (!seed) continue;
    // Its shadow winding: signed crossings of the ray to its right (Sunday's rule).
    int w = 0;
    for (std::size_t k = 4; k < cs.size(); ++k) {
      const QP2 a = q2(cs[k].a), b = q2(cs[k].b);
      if (a[1] <= (*seed)[1] && (*seed)[1] < b[1] && orient(a, b, *seed) > 0) w += cs[k].w.shadow;
      if (b[1] <= (*seed)[1] && (*seed)[1] < a[1] && orient(a, b, *seed) < 0) w -= cs[k].w.shadow;
    }
    hidden_seeds += w > 0;
    std::vector<WCurve> kept(cs.begin(), cs.begin() + 4);
    if (own_fence) {
      for (WCurve& c : kept) c.w.fence = 1;
    } else {
      const std::array<EP2, 4> corner{EP2(EK::FT(x0), EK::FT(y0)), EP2(EK::FT(x1), EK::FT(y0)), EP2(EK::FT(x1), EK::FT(y1)),
                                      EP2(EK::FT(x0), EK::FT(y1))};
      for (std::size_t k = 0; k < 4; ++k) kept.push_back({corner[k], corner[(k + 1) % 4], Winding{0, 0, 1}, std::nullopt, std::nullopt});
    }
    // The shadow curves that miss the fence left out, the rest trimmed to a rectangle a quarter
    // wider on each side (trim_to_rectangle: their ends outside it moved onto it, on the same lines).
    const std::array<double, 4> wider{x0.get_d() - 0.25, x1.get_d() + 0.25, y0.get_d() - 0.25, y1.get_d() + 0.25};
    for (std::size_t k = 4; k < cs.size(); ++k) {
      const QP2 a = q2(cs[k].a), b = q2(cs[k].b);
      const bool misses = (a[0] < x0 && b[0] < x0) || (a[0] > x1 && b[0] > x1) || (a[1] < y0 && b[1] < y0) || (a[1] > y1 && b[1] > y1);
      if (misses) continue;
      kept.push_back(cs[k]);
      CGAL::Protect_FPU_rounding<true> upward;
      trim_to_rectangle(kept.back(), wider);
      trimmed += bool(kept.back().line);
    }
    dropped_some += kept.size() < cs.size() + (own_fence ? 0 : 4);
    std::size_t e1 = 0, e2 = 0;
    std::vector<Face> plain = plain_faces(cs, e1);
    std::vector<Face> seeded = filtered_faces(kept, e2, nullptr, trial % 4 >= 2, WindingSeed{EP2(EK::FT((*seed)[0]), EK::FT((*seed)[1])), w});
    auto inside = [](std::vector<Face> fs) {
      fs.erase(std::remove_if(fs.begin(), fs.end(), [](const Face& f) { return f.region == Region::Outside; }), fs.end());
      return fs;
    };
    plain = inside(plain);
    seeded = inside(seeded);
    CAPTURE((*seed)[0], (*seed)[1], w, describe(plain), describe(seeded));
    REQUIRE(plain == seeded);
    ++compared;
  }
  INFO("scenes " << compared << ", with curves left out " << dropped_some << ", seeds in a shadow " << hidden_seeds
                  << ", curves trimmed " << trimmed);
  CHECK(compared > 150);
  CHECK(trimmed > 100);
  CHECK(dropped_some > 50);
  CHECK(hidden_seeds > 30);
}

// The incidences known by construction (WCurve::on_line, crossings on their segments' lines): a
// predicate on three points of one line, or on two pieces of one line, answered without exact
// arithmetic, where the intervals cannot decide it (non-dyadic points: intervals of positive
// width); the same answers as the plain context's exact fallbacks, which the plain one does take.
TEST_CASE("winding arrangement: points and pieces known on one line are decided without exact arithmetic",
          "[reference][arrangement]") {
  auto pt = [](const Q& x, const Q& y) { return EP2(EK::FT(x), EK::FT(y)); };
  const QP2 u{rat(1, 3), rat(1, 7)}, w{rat(10, 3), rat(22, 7)};
  auto on_uw = [&](const Q& t) { return QP2{u[0] + t * (w[0] - u[0]), u[1] + t * (w[1] - u[1])}; };
  const QP2 m = on_uw(rat(2, 5));
  const EP2 U = pt(u[0], u[1]), W = pt(w[0], w[1]), M = pt(m[0], m[1]);
  const EP2 P = pt(rat(1, 3), rat(5, 1)), R = pt(rat(3, 1), rat(-1, 3));  // a segment across (U, W)
  for (const bool hinted : {true, false}) {
    CAPTURE(hinted);
    const std::optional<std::pair<EP2, EP2>> line = hinted ? std::optional<std::pair<EP2, EP2>>(std::make_pair(U, W)) : std::nullopt;
    const std::vector<WCurve> in{{U, M, {0, 1}, std::nullopt, line},  // two pieces of (U, W), knowing it
                                 {M, W, {0, 1}, std::nullopt, line},
                                 {W, U, {1, 0}, std::nullopt, std::nullopt},  // the whole edge, as a neighbour's shadow
                                 {P, R, {1, 0}, std::nullopt, std::nullopt}};
    WindingContext ctx;
    CGAL::Protect_FPU_rounding<true> upward;
    const std::vector<WindingContext::Curve> cs = ctx.add(in);
    REQUIRE(cs.size() == 4);
    const WindingContext::Point pu = ctx.point(U), pw = ctx.point(W), pm = ctx.point(M);
    CHECK(ctx.orientation(pu, pw, pm) == CGAL::COLLINEAR);
    CHECK(ctx.orientation(pm, pu, pw) == CGAL::COLLINEAR);
    CHECK(ctx.compare_slope(cs[0].seg, cs[2].seg) == CGAL::EQUAL);
    CHECK(ctx.compare_slope(cs[1].seg, cs[0].seg) == CGAL::EQUAL);
    // The crossing of the whole edge with (P, R) lies on the pieces' line.
    const WindingContext::Point x = ctx.crossing(cs[2].seg, cs[3].seg, {-100, 100, -100, 100});
    CHECK(ctx.orientation(pu, pm, x) == CGAL::COLLINEAR);
    // A point off the line: decided, hinted or not.
    CHECK(ctx.orientation(pu, pw, ctx.point(P)) == CGAL::LEFT_TURN);
    if (hinted) CHECK(ctx.exact_evaluations() == 0);
    else CHECK(ctx.exact_evaluations() > 0);  // the plain context needs the exact values there
  }
}
