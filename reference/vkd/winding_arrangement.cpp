// The arrangement of winding curves (winding_arrangement.h): CGAL's sweep on vkd's segment traits
// over identified points, each predicate decided on intervals and, when they do not decide it, on
// exact rationals. Nothing here rounds: exact values are rationals throughout.
#include "vkd/winding_arrangement.h"

#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/FPU.h>
#include <CGAL/Uncertain.h>

#include <algorithm>
#include <stdexcept>
#include <unordered_set>

#include "vkd/rational_interval.h"
#include "vkd/recipe_point.h"

namespace vkd::exact_detail {

namespace {

CGAL::Comparison_result sign_of(int s) { return s < 0 ? CGAL::SMALLER : s > 0 ? CGAL::LARGER : CGAL::EQUAL; }

// The order of two intervals when they decide it (one wholly below the other, or both the same
// single value), else nullopt. Comparisons of bounds do not depend on the rounding mode.
std::optional<CGAL::Comparison_result> certain_compare(const IVU& a, const IVU& b) {
  if (a.sup() < b.inf()) return CGAL::SMALLER;
  if (a.inf() > b.sup()) return CGAL::LARGER;
  if (a.inf() == a.sup() && b.inf() == b.sup() && a.inf() == b.inf()) return CGAL::EQUAL;
  return std::nullopt;
}
// The sign of an interval when it decides it ([0, 0] is exactly zero: the interval holds the value).
std::optional<int> certain_sign(const IVU& a) {
  if (a.inf() > 0) return 1;
  if (a.sup() < 0) return -1;
  if (a.inf() == 0 && a.sup() == 0) return 0;
  return std::nullopt;
}

// A rational point in homogeneous integer coordinates: (X, Y, W) = (x_n y_d, y_n x_d, x_d y_d)
// (or (x_n, y_n, d) with one denominator d), the point (X / W, Y / W), W > 0. The crossing below
// is computed on them, and the predicates' exact signs after it without reducing a fraction: the
// sign of an expression is that of its homogeneous form times positive powers of the W's.
struct Homogeneous {
  mpz_class X, Y, W;
  explicit Homogeneous(const QP2& p) {
    const mpz_class &xn = p[0].get_num(), &xd = p[0].get_den(), &yn = p[1].get_num(), &yd = p[1].get_den();
    if (xd == yd) {
      X = xn, Y = yn, W = xd;
    } else {
      X = xn * yd, Y = yn * xd, W = xd * yd;
    }
  }
};

// The crossing of the lines a0 a1 and b0 b1 (not parallel), exactly: in homogeneous integer
// coordinates (the line through two points and the point of two lines are cross products), then
// one gcd per coordinate.
QP2 crossing_value(const QP2& a0, const QP2& a1, const QP2& b0, const QP2& b1) {
  using H = std::array<mpz_class, 3>;
  auto homogeneous = [](const QP2& p) -> H {
    Homogeneous h(p);
    return {std::move(h.X), std::move(h.Y), std::move(h.W)};
  };
  auto cross = [](const H& p, const H& q) -> H {
    return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
  };
  const H c = cross(cross(homogeneous(a0), homogeneous(a1)), cross(homogeneous(b0), homogeneous(b1)));
  QP2 out{mpq_class(c[0], c[2]), mpq_class(c[1], c[2])};
  out[0].canonicalize();
  out[1].canonicalize();
  return out;
}

// sign((b - a) x (c - a)): det[a; b; c] of the homogeneous rows is that times W_a W_b W_c.
int orientation_sign(const QP2& pa, const QP2& pb, const QP2& pc) {
  const Homogeneous a(pa), b(pb), c(pc);
  const mpz_class d = a.X * (b.Y * c.W - b.W * c.Y) - a.Y * (b.X * c.W - b.W * c.X) + a.W * (b.X * c.Y - b.Y * c.X);
  return sgn(d);
}

// sign((p1 - p0)_y (q1 - q0)_x - (q1 - q0)_y (p1 - p0)_x): each difference is (X1 W0 - X0 W1) /
// (W0 W1) with a positive denominator, common to both coordinates of one segment.
int slope_sign(const QP2& p0_, const QP2& p1_, const QP2& q0_, const QP2& q1_) {
  const Homogeneous p0(p0_), p1(p1_), q0(q0_), q1(q1_);
  const mpz_class pdx = p1.X * p0.W - p0.X * p1.W, pdy = p1.Y * p0.W - p0.Y * p1.W;
  const mpz_class qdx = q1.X * q0.W - q0.X * q1.W, qdy = q1.Y * q0.W - q0.Y * q1.W;
  return sgn(mpz_class(pdy * qdx - qdy * pdx));
}

}  // namespace

void trim_to_rectangle(WCurve& c, const std::array<double, 4>& r) {
  const EP2 A = c.a, B = c.b;
  const auto &a0 = CGAL::approx(A), &b0 = CGAL::approx(B);
  std::array<IVU, 2> ia{a0.x(), a0.y()}, ib{b0.x(), b0.y()};
  const std::array<IVU, 2> A_iv = ia, B_iv = ib;
  bool moved = false;
  for (int k = 0; k < 4; ++k) {
    const int ax = k / 2, o = 1 - ax;
    const double bound = r[std::size_t(k)];
    auto out = [&](const std::array<IVU, 2>& p) { return k % 2 == 0 ? p[ax].sup() < bound : p[ax].inf() > bound; };
    auto in = [&](const std::array<IVU, 2>& p) { return k % 2 == 0 ? p[ax].inf() > bound : p[ax].sup() < bound; };
    const bool a_out = out(ia) && in(ib), b_out = out(ib) && in(ia);
    if (!a_out && !b_out) continue;
    const IVU d = B_iv[ax] - A_iv[ax];
    if (!(d.inf() > 0 || d.sup() < 0)) continue;
    const IVU u = A_iv[o] + (IVU(bound) - A_iv[ax]) * (B_iv[o] - A_iv[o]) / d;
    // The cut lies between the current ends.
    const double lo = std::max(u.inf(), std::min(ia[o].inf(), ib[o].inf())), hi = std::min(u.sup(), std::max(ia[o].sup(), ib[o].sup()));
    std::array<IVU, 2> p;
    p[ax] = IVU(bound);
    p[o] = IVU(lo, hi);
    const EP2 q = recipe_point(
        p[0], p[1],
        [A, B, bound, ax, o] {
          const QP2 a = exact_of(A), b = exact_of(B);
          QP2 e;
          e[ax] = mpq_class(bound);
          e[o] = a[o] + (e[ax] - a[ax]) * (b[o] - a[o]) / (b[ax] - a[ax]);
          return e;
        },
        [A, B, bound, ax, o](DDP2& e) {  // the same formula on the ends' enclosures
          const DDP2 a = enclosure_of(A), b = enclosure_of(B);
          e[ax] = DDInterval(bound);
          DDInterval t;
          if (!divide(e[ax] - a[ax], b[ax] - a[ax], t)) return false;
          e[o] = a[o] + t * (b[o] - a[o]);
          return true;
        });
    if (a_out) c.a = q, ia = p;
    else c.b = q, ib = p;
    moved = true;
  }
  if (moved && !c.line) c.line.emplace(A, B);  // (a line given already stays: it holds A and B)
}

int WindingContext::id_of(const EP2& p) {
  const CGAL::Handle::Id_type key = static_cast<const CGAL::Handle&>(p).id();  // the representation: one per object
  auto it = by_object_.find(key);
  if (it != by_object_.end()) return it->second;
  const int id = int(points_.size());
  const auto& a = CGAL::approx(p);
  points_.push_back({a.x(), a.y(), id});
  objects_.emplace_back(p);
  crossing_of_.push_back({-1, -1});
  exact_.emplace_back();
  by_object_.emplace(key, id);
  return id;
}

namespace {
// Orders on_line_'s (point, line) entries by point alone, for equal_range.
struct ByPoint {
  bool operator()(const std::pair<int, std::array<int, 2>>& e, int x) const { return e.first < x; }
  bool operator()(int x, const std::pair<int, std::array<int, 2>>& e) const { return x < e.first; }
};
}  // namespace

bool WindingContext::on_line(int x, const std::array<int, 2>& L) const {
  if (x == L[0] || x == L[1]) return true;
  const std::array<int, 2>& cr = crossing_of_[std::size_t(x)];
  if (cr[0] >= 0) return seg_line_[std::size_t(cr[0])] == L || seg_line_[std::size_t(cr[1])] == L;
  return std::binary_search(on_line_.begin(), on_line_.end(), std::make_pair(x, L));
}

bool WindingContext::known_collinear(int p, int q, int r) const {
  // A line that all three lie on: one that p, q or r is known on (by its recorded incidences or,
  // for a crossing, its segments' lines); a line's two points alone are not three.
  auto try_lines_of = [&](int x) {
    const std::array<int, 2>& cr = crossing_of_[std::size_t(x)];
    if (cr[0] >= 0) {
      for (int sg : cr) {
        const std::array<int, 2>& L = seg_line_[std::size_t(sg)];
        if (on_line(p, L) && on_line(q, L) && on_line(r, L)) return true;
      }
      return false;
    }
    const auto lines = std::equal_range(on_line_.begin(), on_line_.end(), x, ByPoint{});
    for (auto k = lines.first; k != lines.second; ++k)
      if (on_line(p, k->second) && on_line(q, k->second) && on_line(r, k->second)) return true;
    return false;
  };
  return try_lines_of(p) || try_lines_of(q) || try_lines_of(r);
}

std::vector<WindingContext::Curve> WindingContext::add(const std::vector<WCurve>& in) {
  std::vector<Curve> out;
  out.reserve(in.size());
  for (const WCurve& c : in) {
    Point a = points_[std::size_t(id_of(c.a))];
    Point b = points_[std::size_t(id_of(c.b))];
    const CGAL::Comparison_result k = compare_xy(a, b);
    if (k == CGAL::EQUAL) continue;
    Winding w = c.w;
    if (k == CGAL::LARGER) {
      std::swap(a, b);
      w = -w;
    }
    const int s = int(seg_ends_.size());
    if (c.line) {  // the line's points, left to right like the curve's ends (the line holds both)
      Point p = points_[std::size_t(id_of(c.line->first))];
      Point q = points_[std::size_t(id_of(c.line->second))];
      if (compare_xy(p, q) == CGAL::LARGER) std::swap(p, q);
      seg_ends_.push_back({p.id, q.id});
    } else {
      seg_ends_.push_back({a.id, b.id});
    }
    // The line it is known to lie on, for the incidences: its on_line, else its segment's line;
    // its ends (and its line points) are on it.
    std::array<int, 2> L = seg_ends_.back();
    if (c.on_line) L = {id_of(c.on_line->first), id_of(c.on_line->second)};
    if (L[0] > L[1]) std::swap(L[0], L[1]);
    seg_line_.push_back(L);
    for (int e : {a.id, b.id, seg_ends_.back()[0], seg_ends_.back()[1]})
      if (e != L[0] && e != L[1]) on_line_.emplace_back(e, L);
    seg_vertical_.push_back(compare_x(a, b) == CGAL::EQUAL);
    out.push_back({a, b, s, w});
  }
  std::sort(on_line_.begin(), on_line_.end());  // (searched by point; none are added after add())
  return out;
}

const QP2& WindingContext::exact_nearest(int id) {
  std::optional<QP2>& e = exact_[std::size_t(id)];
  if (e) return *e;
  ++exact_count_;
  const std::array<int, 2> cr = crossing_of_[std::size_t(id)];
  if (const std::optional<EP2>& o = objects_[std::size_t(id)]) {  // an input object, or a crossing's (object())
    e = exact_of(*o);
    return *e;
  }
  const std::array<int, 2> s = seg_ends_[std::size_t(cr[0])], t = seg_ends_[std::size_t(cr[1])];
  e = crossing_value(exact_nearest(s[0]), exact_nearest(s[1]), exact_nearest(t[0]), exact_nearest(t[1]));
  return *e;
}

const DDP2& WindingContext::enclosure(int id) {
  if (enclosures_.size() < points_.size()) enclosures_.resize(points_.size());
  if (const std::optional<DDP2>& d = enclosures_[std::size_t(id)]) return *d;
  DDP2 e;
  bool made = false;
  if (const std::optional<EP2>& o = objects_[std::size_t(id)]) {
    e = enclosure_of(*o);
    made = true;
  } else if (!exact_[std::size_t(id)]) {
    const std::array<int, 2> cr = crossing_of_[std::size_t(id)];
    const std::array<int, 2> s = seg_ends_[std::size_t(cr[0])], t = seg_ends_[std::size_t(cr[1])];
    const DDP2 a0 = enclosure(s[0]), a1 = enclosure(s[1]), b0 = enclosure(t[0]), b1 = enclosure(t[1]);
    made = crossing_enclosure(a0, a1, b0, b1, e);
  }
  // An enclosure around a double (a coordinate that may be that double exactly, as on
  // axis-aligned scenes; almost never otherwise): the exact value instead, whose intervals are
  // that double alone where it is one, for every later filter (the point's object's too).
  auto around_a_double = [](const DDInterval& d) {
    const IVU i = narrowed_interval(IVU(-HUGE_VAL, HUGE_VAL), d);
    return i.inf() < i.sup() && std::nextafter(i.inf(), HUGE_VAL) < i.sup();
  };
  if (made && (around_a_double(e[0]) || around_a_double(e[1]))) made = false;
  if (!made) {  // as said, or a crossing whose exact value is known, or whose divisor the enclosures do not separate from zero
    const QP2& q = exact_nearest(id);
    e = {dd_interval(q[0]), dd_interval(q[1])};
  }
  enclosures_[std::size_t(id)] = e;  // (the vector was sized before any recursion)
  return *enclosures_[std::size_t(id)];
}

const QP2& WindingContext::exact_here(int id) {
  const std::optional<QP2>& e = exact_[std::size_t(id)];
  if (e) return *e;
  CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);  // CGAL's lazy evaluation assumes it
  return exact_nearest(id);
}

const EP2& WindingContext::object(int id) {
  std::optional<EP2>& o = objects_[std::size_t(id)];
  if (o) return *o;
  if (const std::optional<QP2>& e = exact_[std::size_t(id)]) {
    o = known_point(*e);
    return *o;
  }
  // A crossing not yet evaluated: its interval now, its rational (crossing_value, from the exact
  // values of the input objects at the segments' ends) only if some later predicate or integration
  // asks for it; exact_nearest then takes it from the object.
  const std::array<int, 2> cr = crossing_of_[std::size_t(id)];
  const std::array<int, 2> s = seg_ends_[std::size_t(cr[0])], t = seg_ends_[std::size_t(cr[1])];
  const Point& p = points_[std::size_t(id)];
  const EP2 &a0 = *objects_[std::size_t(s[0])], &a1 = *objects_[std::size_t(s[1])], &b0 = *objects_[std::size_t(t[0])],
            &b1 = *objects_[std::size_t(t[1])];
  IVU x = p.x, y = p.y;
  if (const std::optional<DDP2>& d = enclosures_.size() > std::size_t(id) ? enclosures_[std::size_t(id)] : std::nullopt) {
    // Its enclosure is known (the point was integrated): the intervals around it, narrower.
    x = narrowed_interval(x, (*d)[0]), y = narrowed_interval(y, (*d)[1]);
  }
  o = recipe_point(
      x, y, [a0, a1, b0, b1] { return crossing_value(exact_of(a0), exact_of(a1), exact_of(b0), exact_of(b1)); },
      [a0, a1, b0, b1](DDP2& e) {
        return crossing_enclosure(enclosure_of(a0), enclosure_of(a1), enclosure_of(b0), enclosure_of(b1), e);
      });
  return *o;
}

CGAL::Comparison_result WindingContext::compare_x(const Point& p, const Point& q) {
  if (p.id == q.id) return CGAL::EQUAL;
  if (const auto c = certain_compare(p.x, q.x)) return *c;
  const QP2 &a = exact_here(p.id), &b = exact_here(q.id);
  return sign_of(cmp(a[0], b[0]));
}

CGAL::Comparison_result WindingContext::compare_y(const Point& p, const Point& q) {
  if (p.id == q.id) return CGAL::EQUAL;
  if (const auto c = certain_compare(p.y, q.y)) return *c;
  const QP2 &a = exact_here(p.id), &b = exact_here(q.id);
  return sign_of(cmp(a[1], b[1]));
}

CGAL::Comparison_result WindingContext::compare_xy(const Point& p, const Point& q) {
  if (p.id == q.id) return CGAL::EQUAL;
  const CGAL::Comparison_result c = compare_x(p, q);
  return c != CGAL::EQUAL ? c : compare_y(p, q);
}

CGAL::Orientation WindingContext::orientation(const Point& p, const Point& q, const Point& r) {
  if (p.id == q.id || q.id == r.id || p.id == r.id) return CGAL::COLLINEAR;
  if (const auto s = certain_sign((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x))) return CGAL::Orientation(*s);
  // All three on one line by construction (p, q, r are distinct).
  if (known_collinear(p.id, q.id, r.id)) return CGAL::COLLINEAR;
  const QP2 &a = exact_here(p.id), &b = exact_here(q.id), &c = exact_here(r.id);
  return CGAL::Orientation(orientation_sign(a, b, c));
}

CGAL::Orientation WindingContext::side(int s, const Point& p) {
  const std::array<int, 2> e = seg_ends_[std::size_t(s)];
  return orientation(points_[std::size_t(e[0])], points_[std::size_t(e[1])], p);
}

int WindingContext::area_sign(const std::vector<int>& ring) {
  {
    CGAL::Protect_FPU_rounding<true> up;
    const Point& o = points_[std::size_t(ring[0])];
    IVU a(0);
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
      const Point &p = points_[std::size_t(ring[k])], &q = points_[std::size_t(ring[k + 1])];
      a += (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x);
    }
    if (const auto s = certain_sign(a)) return *s;
  }
  const QP2& o = exact_nearest(ring[0]);
  mpq_class a = 0;
  for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
    const QP2 &p = exact_nearest(ring[k]), &q = exact_nearest(ring[k + 1]);
    a += (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0]);
  }
  return sgn(a);
}

bool WindingContext::collinear(int a, int b, int c) {
  CGAL::Protect_FPU_rounding<true> up;
  return orientation(points_[std::size_t(a)], points_[std::size_t(b)], points_[std::size_t(c)]) == CGAL::COLLINEAR;
}

CGAL::Comparison_result WindingContext::compare_slope(int s, int t) {
  const std::array<int, 2> a = seg_ends_[std::size_t(s)], b = seg_ends_[std::size_t(t)];
  const std::array<int, 2> &la = seg_line_[std::size_t(s)], &lb = seg_line_[std::size_t(t)];
  if (la == lb) return CGAL::EQUAL;  // one known line
  const Point &a0 = points_[std::size_t(a[0])], &a1 = points_[std::size_t(a[1])];
  const Point &b0 = points_[std::size_t(b[0])], &b1 = points_[std::size_t(b[1])];
  // dy_a / dx_a against dy_b / dx_b, both dx > 0 (left to right, not vertical).
  if (const auto g = certain_sign((a1.y - a0.y) * (b1.x - b0.x) - (b1.y - b0.y) * (a1.x - a0.x))) return sign_of(*g);
  // One line by construction: the points of one's known line known on the other's.
  if ((on_line(lb[0], la) && on_line(lb[1], la)) || (on_line(la[0], lb) && on_line(la[1], lb))) return CGAL::EQUAL;
  const QP2 &p0 = exact_here(a[0]), &p1 = exact_here(a[1]), &q0 = exact_here(b[0]), &q1 = exact_here(b[1]);
  return sign_of(slope_sign(p0, p1, q0, q1));
}

WindingContext::Point WindingContext::crossing(int s, int t, const std::array<double, 4>& box) {
  if (s > t) std::swap(s, t);
  const std::uint64_t key = (std::uint64_t(std::uint32_t(s)) << 32) | std::uint32_t(t);
  auto it = by_crossing_.find(key);
  if (it != by_crossing_.end()) return points_[std::size_t(it->second)];
  const int id = int(points_.size());
  points_.push_back({IVU(0), IVU(0), id});
  objects_.emplace_back();
  crossing_of_.push_back({s, t});
  exact_.emplace_back();
  by_crossing_.emplace(key, id);
  const std::array<int, 2> a = seg_ends_[std::size_t(s)], b = seg_ends_[std::size_t(t)];
  const Point a0 = points_[std::size_t(a[0])], a1 = points_[std::size_t(a[1])];
  const Point b0 = points_[std::size_t(b[0])], b1 = points_[std::size_t(b[1])];
  const IVU dax = a1.x - a0.x, day = a1.y - a0.y, dbx = b1.x - b0.x, dby = b1.y - b0.y;
  const IVU d = dax * dby - day * dbx;
  Point& p = points_.back();
  if (d.inf() > 0 || d.sup() < 0) {
    const IVU u = ((b0.x - a0.x) * dby - (b0.y - a0.y) * dbx) / d;
    // The crossing lies on both curves: within the intersection of their boxes.
    const IVU x = a0.x + u * dax, y = a0.y + u * day;
    const double xl = std::max(x.inf(), box[0]), xh = std::min(x.sup(), box[1]);
    const double yl = std::max(y.inf(), box[2]), yh = std::min(y.sup(), box[3]);
    if (xl <= xh && yl <= yh) {
      p.x = IVU(xl, xh);
      p.y = IVU(yl, yh);
      return p;
    }
  }
  // Nearly parallel in intervals: the point's interval from its exact value.
  const QP2& e = exact_here(id);
  CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
  p.x = rational_interval(e[0]);
  p.y = rational_interval(e[1]);
  return p;
}

namespace {

// CGAL arrangement traits (ArrangementXMonotoneTraits_2, no left comparison, no merging) on the
// context's identified points; every functor answers from the context's exact predicates.
class WindingTraits {
 public:
  using Point_2 = WindingContext::Point;
  using X_monotone_curve_2 = WindingContext::Curve;
  using Curve_2 = X_monotone_curve_2;
  using Multiplicity = std::size_t;
  using Has_left_category = CGAL::Tag_false;
  using Has_merge_category = CGAL::Tag_false;
  using Has_do_intersect_category = CGAL::Tag_false;
  using Left_side_category = CGAL::Arr_oblivious_side_tag;
  using Bottom_side_category = CGAL::Arr_oblivious_side_tag;
  using Top_side_category = CGAL::Arr_oblivious_side_tag;
  using Right_side_category = CGAL::Arr_oblivious_side_tag;

  explicit WindingTraits(WindingContext* c = nullptr) : c_(c) {}
  WindingContext& context() const { return *c_; }

  struct Compare_x_2 {
    WindingContext* c;
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const { return c->compare_x(p, q); }
  };
  struct Compare_xy_2 {
    WindingContext* c;
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const { return c->compare_xy(p, q); }
  };
  struct Construct_min_vertex_2 {
    const Point_2& operator()(const X_monotone_curve_2& cv) const { return cv.l; }
  };
  struct Construct_max_vertex_2 {
    const Point_2& operator()(const X_monotone_curve_2& cv) const { return cv.r; }
  };
  struct Is_vertical_2 {
    WindingContext* c;
    bool operator()(const X_monotone_curve_2& cv) const { return c->vertical(cv.seg); }
  };
  // p (in cv's x-range) below, on or above cv.
  struct Compare_y_at_x_2 {
    WindingContext* c;
    CGAL::Comparison_result operator()(const Point_2& p, const X_monotone_curve_2& cv) const {
      if (p.id == cv.l.id || p.id == cv.r.id) return CGAL::EQUAL;
      if (c->vertical(cv.seg)) {
        const CGAL::Comparison_result a = c->compare_y(p, cv.l), b = c->compare_y(p, cv.r);
        return a == b ? a : CGAL::EQUAL;
      }
      return CGAL::Comparison_result(int(c->side(cv.seg, p)));  // left of left -> right: above
    }
  };
  // cv1 against cv2 just right of their common point: by slope, a vertical curve above all.
  struct Compare_y_at_x_right_2 {
    WindingContext* c;
    CGAL::Comparison_result operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, const Point_2&) const {
      if (a.seg == b.seg) return CGAL::EQUAL;
      const bool va = c->vertical(a.seg), vb = c->vertical(b.seg);
      if (va || vb) return va == vb ? CGAL::EQUAL : va ? CGAL::LARGER : CGAL::SMALLER;
      return c->compare_slope(a.seg, b.seg);
    }
  };
  struct Equal_2 {
    WindingContext* c;
    bool operator()(const Point_2& p, const Point_2& q) const { return c->compare_xy(p, q) == CGAL::EQUAL; }
    bool operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b) const {
      return (*this)(a.l, b.l) && (*this)(a.r, b.r);
    }
  };
  struct Split_2 {
    void operator()(const X_monotone_curve_2& cv, const Point_2& p, X_monotone_curve_2& c1, X_monotone_curve_2& c2) const {
      c1 = cv;
      c1.r = p;
      c2 = cv;
      c2.l = p;
    }
  };
  struct Intersect_2 {
    WindingContext* c;
    template <class OutputIterator>
    OutputIterator operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b, OutputIterator oi) const;
  };

  Compare_x_2 compare_x_2_object() const { return {c_}; }
  Compare_xy_2 compare_xy_2_object() const { return {c_}; }
  Construct_min_vertex_2 construct_min_vertex_2_object() const { return {}; }
  Construct_max_vertex_2 construct_max_vertex_2_object() const { return {}; }
  Is_vertical_2 is_vertical_2_object() const { return {c_}; }
  Compare_y_at_x_2 compare_y_at_x_2_object() const { return {c_}; }
  Compare_y_at_x_right_2 compare_y_at_x_right_2_object() const { return {c_}; }
  Equal_2 equal_2_object() const { return {c_}; }
  Split_2 split_2_object() const { return {}; }
  Intersect_2 intersect_2_object() const { return {c_}; }

 private:
  WindingContext* c_;
};

// The intersection of two curves: nothing, one point (an input point object when the crossing is
// one: a shared end, an end on the other curve), or their overlap (collinear curves), whose
// winding increments are the sum of both.
template <class OutputIterator>
OutputIterator WindingTraits::Intersect_2::operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b,
                                                       OutputIterator oi) const {
  using Ipt = std::pair<Point_2, Multiplicity>;
  using Result = boost::variant<Ipt, X_monotone_curve_2>;
  // Certainly disjoint bounding boxes (the intervals hold the exact values).
  if (a.r.x.sup() < b.l.x.inf() || b.r.x.sup() < a.l.x.inf()) return oi;
  const double aylo = std::min(a.l.y.inf(), a.r.y.inf()), ayhi = std::max(a.l.y.sup(), a.r.y.sup());
  const double bylo = std::min(b.l.y.inf(), b.r.y.inf()), byhi = std::max(b.l.y.sup(), b.r.y.sup());
  if (ayhi < bylo || byhi < aylo) return oi;
  auto on_a = [&](const Point_2& p) { return p.id == a.l.id || p.id == a.r.id ? CGAL::COLLINEAR : c->side(a.seg, p); };
  auto on_b = [&](const Point_2& p) { return p.id == b.l.id || p.id == b.r.id ? CGAL::COLLINEAR : c->side(b.seg, p); };
  const int o1 = on_a(b.l), o2 = on_a(b.r);
  if (o1 * o2 > 0) return oi;
  if (o1 == 0 && o2 == 0) {  // collinear: the overlap of [a.l, a.r] and [b.l, b.r]
    const Point_2& lo = c->compare_xy(a.l, b.l) == CGAL::SMALLER ? b.l : a.l;
    const Point_2& hi = c->compare_xy(a.r, b.r) == CGAL::SMALLER ? a.r : b.r;
    const CGAL::Comparison_result k = c->compare_xy(lo, hi);
    if (k == CGAL::LARGER) return oi;
    if (k == CGAL::EQUAL) {
      *oi++ = Result(Ipt(hi, 0));
      return oi;
    }
    *oi++ = Result(X_monotone_curve_2{lo, hi, a.seg, a.w + b.w});
    return oi;
  }
  const int o3 = on_b(a.l), o4 = on_b(a.r);
  if (o3 * o4 > 0) return oi;
  // One common point: an end of one on the other, or a proper crossing.
  const Point_2* p = o1 == 0 ? &b.l : o2 == 0 ? &b.r : o3 == 0 ? &a.l : o4 == 0 ? &a.r : nullptr;
  if (p) {
    *oi++ = Result(Ipt(*p, 1));
    return oi;
  }
  const std::array<double, 4> box{std::max(a.l.x.inf(), b.l.x.inf()), std::min(a.r.x.sup(), b.r.x.sup()),
                                  std::max(aylo, bylo), std::min(ayhi, byhi)};
  *oi++ = Result(Ipt(c->crossing(a.seg, b.seg, box), 1));
  return oi;
}



using WindingArrangement = CGAL::Arrangement_2<WindingTraits, CGAL::Arr_face_extended_dcel<WindingTraits, FaceLabel>>;

}  // namespace

void winding_faces(const std::vector<WCurve>& in, WindingFaces& out, const std::optional<WindingSeed>& seed) {
  using Arr = WindingArrangement;
  WindingContext& ctx = out.points;
  WindingTraits traits(&ctx);
  Arr arr(&traits);
  out.curves = in.size();
  int seed_id = -1;
  {
    CGAL::Protect_FPU_rounding<true> up;  // the traits' intervals; exact fallbacks switch to nearest
    const std::vector<WindingContext::Curve> cs = ctx.add(in);
    if (seed) {  // the seed as an isolated point of the same sweep
      const std::vector<WindingContext::Point> p{ctx.point(seed->point)};
      seed_id = p[0].id;
      CGAL::insert_empty(arr, cs.begin(), cs.end(), p.begin(), p.end());
    } else {
      CGAL::insert(arr, cs.begin(), cs.end());
    }
  }
  out.edges = arr.number_of_edges();
  auto region_of = [](const FaceLabel& L) {
    return L.receiver == 0 ? Region::Outside : (L.shadow == 0 ? Region::Visible : Region::Hidden);
  };
  // Winding numbers by a breadth-first walk from `start` into the faces `enter` admits, each
  // labelled by `label` (given the face it is entered from, the curve's increments and the sign of
  // the crossing).
  auto walk = [&](Arr::Face_handle start, auto&& enter, auto&& label) {
    std::vector<Arr::Face_handle> queue{start};
    auto visit = [&](Arr::Face_handle f, Arr::Ccb_halfedge_circulator c) {
      const auto first = c;
      do {
        Arr::Face_handle g = c->twin()->face();
        if (enter(g->data())) {
          label(g->data(), f->data(), c->curve().data(), c->direction() == CGAL::ARR_LEFT_TO_RIGHT ? -1 : 1);
          queue.push_back(g);
        }
      } while (++c != first);
    };
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      Arr::Face_handle f = queue[qi];
      for (auto c = f->outer_ccbs_begin(); c != f->outer_ccbs_end(); ++c) visit(f, *c);
      for (auto c = f->inner_ccbs_begin(); c != f->inner_ccbs_end(); ++c) visit(f, *c);
    }
  };
  auto unset = [](const FaceLabel& L) { return L.region == Region::Unset; };
  arr.unbounded_face()->data().region = Region::Outside;
  if (!seed) {  // both windings from the unbounded face (winding 0, 0)
    walk(arr.unbounded_face(), unset, [&](FaceLabel& L, const FaceLabel& from, const Winding& w, int sgn) {
      L.shadow = from.shadow + sgn * w.shadow;
      L.receiver = from.receiver + sgn * w.receiver;
      L.region = region_of(L);
    });
  } else {
    // The receiver and fence windings from the unbounded face (their boundaries are whole; a face
    // is marked Outside once reached), then the shadow windings from the seed's face, inside the
    // fence only.
    walk(arr.unbounded_face(), unset, [&](FaceLabel& L, const FaceLabel& from, const Winding& w, int sgn) {
      L.receiver = from.receiver + sgn * w.receiver;
      L.fence = from.fence + sgn * w.fence;
      L.region = Region::Outside;
    });
    Arr::Face_handle start;
    bool found = false;
    for (auto v = arr.vertices_begin(); v != arr.vertices_end() && !found; ++v)
      if (v->is_isolated() && v->point().id == seed_id) start = v->face(), found = true;
    if (!found) throw std::logic_error("winding arrangement: the seed is not an isolated point");
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
      if (f->data().fence != 0) f->data().region = Region::Unset;
      else if (f->data().receiver != 0) throw std::logic_error("winding arrangement: a face of the receiver outside the fence");
    }
    if (start->data().fence == 0) throw std::logic_error("winding arrangement: the seed is outside the fence");
    start->data().shadow = seed->shadow;
    start->data().region = region_of(start->data());
    walk(start, unset, [&](FaceLabel& L, const FaceLabel& from, const Winding& w, int sgn) {
      L.shadow = from.shadow + sgn * w.shadow;
      L.region = region_of(L);
    });
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
      if (f->data().region == Region::Unset) throw std::logic_error("winding arrangement: a face inside the fence not reached from the seed");
  }
  // The pieces: the faces of one region joined across the edges between them (each group one
  // whole piece; CGAL's remove_edge on each such edge would merge them one by one, relinking
  // boundaries each time), their boundaries traced along the edges between regions, the group on
  // the left: from a boundary halfedge into its target vertex, on to the next boundary halfedge out
  // of that vertex through the group's faces.
  std::vector<Arr::Face_handle> faces;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    f->data().group = int(faces.size());
    faces.push_back(f);
  }
  std::vector<int> parent(faces.size());
  for (std::size_t k = 0; k < parent.size(); ++k) parent[k] = int(k);
  auto root = [&](int k) {
    while (parent[std::size_t(k)] != k) k = parent[std::size_t(k)] = parent[std::size_t(parent[std::size_t(k)])];
    return k;
  };
  auto inner = [](Arr::Halfedge_const_handle h) { return h->face()->data().region == h->twin()->face()->data().region; };
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    if (inner(e)) {
      const int a = root(e->face()->data().group), b = root(e->twin()->face()->data().group);
      if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);  // a group's root: its first face
    }
  const int unbounded = root(arr.unbounded_face()->data().group);
  std::vector<std::vector<std::vector<int>>> cycles(faces.size());
  std::vector<std::vector<std::vector<std::array<int, 2>>>> cycle_lines(faces.size());
  std::unordered_set<const void*> traced;
  for (auto h = arr.halfedges_begin(); h != arr.halfedges_end(); ++h) {
    if (inner(h) || traced.count(&*h)) continue;
    const int g = root(h->face()->data().group);
    if (g == unbounded) continue;
    std::vector<int> cycle;
    std::vector<std::array<int, 2>> lines;
    Arr::Halfedge_const_handle c = h;
    do {
      traced.insert(&*c);
      cycle.push_back(c->source()->point().id);
      lines.push_back(ctx.line_of(c->curve().seg));  // the edge from this vertex on: halfedge c
      Arr::Halfedge_const_handle n = c->next();
      while (inner(n)) n = n->twin()->next();
      c = n;
    } while (c != Arr::Halfedge_const_handle(h));
    cycles[std::size_t(g)].push_back(std::move(cycle));
    cycle_lines[std::size_t(g)].push_back(std::move(lines));
  }
  // Each group's outer boundary runs counter-clockwise (positive area), its holes clockwise.
  for (std::size_t g = 0; g < faces.size(); ++g) {
    if (cycles[g].empty()) continue;
    WindingFace w;
    w.region = faces[g]->data().region;
    for (std::size_t k = 0; k < cycles[g].size(); ++k) {
      const bool outer = ctx.area_sign(cycles[g][k]) > 0;
      (outer ? w.outer : w.holes).push_back(std::move(cycles[g][k]));
      (outer ? w.outer_lines : w.hole_lines).push_back(std::move(cycle_lines[g][k]));
    }
    if (w.outer.size() != 1) throw std::logic_error("winding arrangement: a piece without exactly one outer boundary");
    out.faces.push_back(std::move(w));
  }
}

}  // namespace vkd::exact_detail
