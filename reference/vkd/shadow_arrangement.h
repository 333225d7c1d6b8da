// shadow_arrangement.h: shadows on a receiver and their arrangement (segment traits with identity fast paths, winding numbers, cancelled shared edges).
// Internal to the exact reference: included by reference/vkd/exact_domains.cpp only (one CGAL
// translation unit).
#pragma once
#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "vkd/exact_rational.h"

namespace vkd::exact_detail {

// --- the shadow arrangement ------------------------------------------------------------------
// The same point object: Epeck points are reference-counted handles, and a shared vertex is one
// representation. (CGAL::identical(p, q) would pick its generic overload, which compares the
// addresses of the two handles, not of what they share.)
bool same(const EP2& p, const EP2& q) { return static_cast<const CGAL::Handle&>(p).identical(q); }

// Segment traits whose Intersect_2 answers at once for two segments that share an endpoint (the
// very same point object) and are not collinear: they meet only there. CGAL 5.5's own functor
// intersects their supporting lines, a new lazy point whose comparisons with the shared endpoint
// then fall back to exact arithmetic; adjacent shadows produce this case everywhere. Every other
// case (crossing, collinear overlap) goes to the base functor unchanged.
struct SharedEndpointTraits : CGAL::Arr_segment_traits_2<EK> {
  using Base = CGAL::Arr_segment_traits_2<EK>;
  class Intersect_2 {
    const SharedEndpointTraits& t_;

   public:
    explicit Intersect_2(const SharedEndpointTraits& t) : t_(t) {}
    template <class OutputIterator>
    OutputIterator operator()(const X_monotone_curve_2& c1, const X_monotone_curve_2& c2, OutputIterator oi) const {
      using Intersection_point = std::pair<Point_2, Multiplicity>;
      using Intersection_result = boost::variant<Intersection_point, X_monotone_curve_2>;
      const EP2 &l1 = c1.left(), &r1 = c1.right(), &l2 = c2.left(), &r2 = c2.right();
      const EP2 *s = nullptr, *o1 = nullptr, *o2 = nullptr;
      int shared = 0;
      if (same(l1, l2)) s = &l1, o1 = &r1, o2 = &r2, ++shared;
      if (same(r1, r2)) s = &r1, o1 = &l1, o2 = &l2, ++shared;
      if (same(l1, r2)) s = &l1, o1 = &r1, o2 = &l2, ++shared;
      if (same(r1, l2)) s = &r1, o1 = &l1, o2 = &r2, ++shared;
      if (shared == 1 && CGAL::orientation(*s, *o1, *o2) != CGAL::COLLINEAR) {
        *oi++ = Intersection_result(Intersection_point(*s, 1));
        return oi;
      }
      if (shared > 0) return static_cast<const Base&>(t_).intersect_2_object()(c1, c2, oi);
      // A T-junction (an endpoint of one segment on the other): report that endpoint object
      // itself, not a new intersection point equal to it, which every later comparison would
      // have to evaluate exactly.
      std::vector<Intersection_result> res;
      static_cast<const Base&>(t_).intersect_2_object()(c1, c2, std::back_inserter(res));
      if (res.size() == 1) {
        if (auto* ip = boost::get<Intersection_point>(&res[0])) {
          const EP2* ends[4] = {&l2, &r2, &l1, &r1};
          const X_monotone_curve_2* on[4] = {&c1, &c1, &c2, &c2};
          for (int k = 0; k < 4; ++k)
            if (CGAL::orientation(on[k]->left(), on[k]->right(), *ends[k]) == CGAL::COLLINEAR) {
              ip->first = *ends[k];
              break;
            }
        }
      }
      for (auto& r : res) *oi++ = std::move(r);
      return oi;
    }
  };
  Intersect_2 intersect_2_object() const { return Intersect_2(*this); }

  // Identical point objects (a shared vertex) compare equal at once; CGAL's filtered predicates
  // would find their intervals overlapping and evaluate them exactly first. Everything else goes
  // to the base functors.
  template <class BaseCompare>
  class SameFirst {  // a point comparison that answers EQUAL for the very same object at once
    BaseCompare b_;

   public:
    explicit SameFirst(BaseCompare b) : b_(std::move(b)) {}
    CGAL::Comparison_result operator()(const EP2& p, const EP2& q) const {
      return same(p, q) ? CGAL::EQUAL : b_(p, q);
    }
  };
  using Compare_x_2 = SameFirst<Base::Compare_x_2>;
  using Compare_xy_2 = SameFirst<Base::Compare_xy_2>;
  Compare_x_2 compare_x_2_object() const { return Compare_x_2(Base::compare_x_2_object()); }
  Compare_xy_2 compare_xy_2_object() const { return Compare_xy_2(Base::compare_xy_2_object()); }
  class Compare_y_at_x_2 {
    Base::Compare_y_at_x_2 b_;

   public:
    explicit Compare_y_at_x_2(const Base& t) : b_(t.compare_y_at_x_2_object()) {}
    CGAL::Comparison_result operator()(const EP2& p, const X_monotone_curve_2& cv) const {
      if (same(p, cv.left()) || same(p, cv.right())) return CGAL::EQUAL;
      return b_(p, cv);
    }
  };
  Compare_y_at_x_2 compare_y_at_x_2_object() const { return Compare_y_at_x_2(*this); }
  class Equal_2 {
    Base::Equal_2 b_;

   public:
    explicit Equal_2(const Base& t) : b_(t.equal_2_object()) {}
    bool operator()(const EP2& p, const EP2& q) const { return same(p, q) || b_(p, q); }
    bool operator()(const X_monotone_curve_2& a, const X_monotone_curve_2& b) const { return b_(a, b); }
  };
  Equal_2 equal_2_object() const { return Equal_2(*this); }
};

// Winding increments carried by an arrangement curve: crossing the curve, directed from its
// lexicographically smaller end to its larger one, from its right side to its left side adds
// `shadow` to the number of shadows and `receiver` to the receiver's winding number.
struct Winding {
  int shadow = 0, receiver = 0;
  bool operator==(const Winding& o) const { return shadow == o.shadow && receiver == o.receiver; }
};
struct WindingSum {
  Winding operator()(const Winding& a, const Winding& b) const { return {a.shadow + b.shadow, a.receiver + b.receiver}; }
};
using ArrTraits = CGAL::Arr_curve_data_traits_2<SharedEndpointTraits, Winding, WindingSum>;
enum class Region { Unset, Outside, Visible, Hidden };
struct FaceLabel {
  int shadow = 0, receiver = 0;
  Region region = Region::Unset;
};
using Arrangement = CGAL::Arrangement_2<ArrTraits, CGAL::Arr_face_extended_dcel<ArrTraits, FaceLabel>>;
using ArrCurve = ArrTraits::X_monotone_curve_2;

// What one viewpoint casts on one receiver: the oriented boundary edges of its shadows (each
// shadow a convex polygon, counter-clockwise; an edge shared by two adjacent shadows in opposite
// directions is cancelled before anything is built, since it changes no winding number).
struct ShadowSet {
  bool hides_all = false;  // the viewpoint sees none of the receiver (in its plane, or one shadow covers it)
  bool any = false;        // some occluder casts a shadow of positive area on the receiver's cover
  // Projected vertices. A point that does not depend on the viewpoint (an occluder vertex in the
  // receiver plane, or the cut of an occluder edge by that plane) carries its key (the vertex
  // twice, or the edge's ends sorted), so that the arrangement of several sets uses one object
  // for it; projections of other vertices are the viewpoint's own.
  using Key = std::pair<Vec3, Vec3>;
  std::vector<EP2> points;
  std::vector<std::optional<Key>> keys;
  std::map<QP2, int> by_value;  // points computed eagerly (clipped by the pyramid), by exact value
  int point(EP2 p, std::optional<Key> key = std::nullopt) {
    points.push_back(std::move(p));
    keys.push_back(std::move(key));
    return int(points.size()) - 1;
  }
  int exact_point(const QP2& p) {
    auto it = by_value.find(p);
    if (it != by_value.end()) return it->second;
    const int id = point(EP2(EFT(p[0]), EFT(p[1])));
    by_value.emplace(p, id);
    return id;
  }
  std::map<std::pair<int, int>, int> net;           // (a < b) -> number of edges a->b minus edges b->a
  bool no_edges() const {
    for (const auto& e : net)
      if (e.second != 0) return false;
    return true;
  }
  void add_ring(const std::vector<int>& ring) {
    for (std::size_t k = 0; k < ring.size(); ++k) {
      int a = ring[k], b = ring[(k + 1) % ring.size()];
      if (a == b) continue;
      if (a < b) ++net[{a, b}];
      else --net[{b, a}];
    }
  }
  // The surviving edges as arrangement curves, with their shadow winding increments; `canon`
  // maps each exact point to one object across the sets of an arrangement.
  void curves(std::vector<ArrCurve>& out, std::map<Key, EP2>& canon) const {
    auto obj = [&](int i) -> const EP2& {
      const auto& k = keys[std::size_t(i)];
      return k ? canon.emplace(*k, points[std::size_t(i)]).first->second : points[std::size_t(i)];
    };
    for (const auto& e : net) {
      if (e.second == 0) continue;
      const EP2 &a = obj(e.first.first), &b = obj(e.first.second);
      // e.second edges a->b, interior on their left; seen from the smaller end to the larger.
      const int d = CGAL::compare_xy(a, b) == CGAL::SMALLER ? e.second : -e.second;
      out.emplace_back(SharedEndpointTraits::X_monotone_curve_2(a, b), Winding{d, 0});
    }
  }
};

EP2 ep2(const QP2& p) { return EP2(EFT(p[0]), EFT(p[1])); }

// The visible region of a receiver as one arrangement left it, for the next viewpoint (an
// ancestor: V(y, x, a) is what a's shadows leave of it): the boundary edges of its visible faces,
// each with the visible side on its left, and the viewpoint-independent points by key.
struct VisibleRegion {
  bool valid = false;
  std::vector<std::pair<EP2, EP2>> edges;
  std::map<std::pair<Vec3, Vec3>, EP2> canon;
};

// Sign of the orientation of c relative to the directed line a->b.
int orient(const EP2& a, const EP2& b, const EP2& c) { return int(CGAL::orientation(a, b, c)); }

// True when some edge line of the convex counter-clockwise polygon A has every point of B on its
// closed outer side; `outside(a, b, p)` says p is on that side of the directed line a->b (for
// exact points exactly, for intervals certainly).
template <class P, class Outside>
bool edge_separates(const std::vector<P>& A, const std::vector<P>& B, const Outside& outside) {
  for (std::size_t e = 0; e < A.size(); ++e) {
    bool all_out = true;
    for (const P& p : B)
      if (!outside(A[e], A[(e + 1) % A.size()], p)) {
        all_out = false;
        break;
      }
    if (all_out) return true;
  }
  return false;
}

// A point as an interval pair (IVU: only inside a CGAL::Protect_FPU_rounding<true> scope).
using IV2 = std::array<IVU, 2>;

// overlap_with_area (below) on interval points that hold the exact ones: its exact answer when
// every orientation it depends on is certain, else nullopt. Only inside an upward-rounding scope.
std::optional<bool> overlap_with_area_iv(const std::vector<IV2>& P, const std::vector<IV2>& C) {
  // Some edge line of A has all of B on its closed outer side: true, false, or unknown.
  auto separates = [](const std::vector<IV2>& A, const std::vector<IV2>& B) -> std::optional<bool> {
    bool unknown = false;
    for (std::size_t e = 0; e < A.size(); ++e) {
      const IV2 &a = A[e], &b = A[(e + 1) % A.size()];
      int state = 1;  // 1: every point certainly out, 0: some point certainly in, 2: unknown
      for (const IV2& p : B) {
        const IVU o = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        if (o.inf() > 0) {
          state = 0;
          break;
        }
        if (!(o.sup() <= 0)) state = 2;
      }
      if (state == 1) return true;
      if (state == 2) unknown = true;
    }
    if (unknown) return std::nullopt;
    return false;
  };
  const std::optional<bool> s1 = separates(P, C);
  if (s1 == std::optional<bool>(true)) return false;
  const std::optional<bool> s2 = separates(C, P);
  if (s2 == std::optional<bool>(true)) return false;
  if (s1 && s2) return true;
  return std::nullopt;
}

// True when the convex counter-clockwise polygons P and C overlap with positive area: no edge line
// of either one has the other entirely on its closed outer side.
bool overlap_with_area(const std::vector<EP2>& P, const std::vector<EP2>& C) {
  auto outside = [](const EP2& a, const EP2& b, const EP2& p) { return orient(a, b, p) <= 0; };
  return !edge_separates(P, C, outside) && !edge_separates(C, P, outside);
}

}  // namespace vkd::exact_detail
