// winding_arrangement.h: the pieces of an arrangement of oriented segments labelled by winding
// numbers (a receiver's boundary and the surviving shadow edges on it), built by CGAL's sweep on
// vkd's own segment traits: points are identified (an input point object, or the crossing of two
// input segments), every predicate is decided on intervals first and on exact rationals when the
// interval does not decide it, and no exact number is built for a point that no undecided
// predicate and no output needs.
// The sweep and its traits live in winding_arrangement.cpp (a CGAL translation unit of its own);
// this header names only CGAL's number types and Epeck's point.
#pragma once
#include "vkd/cgal_kernel.h"  // first: it picks CGAL's exact number type

#include <gmpxx.h>

#include <CGAL/Interval_nt.h>

#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "vkd/dd_interval.h"
#include "vkd/polygon_integral.h"

namespace vkd::exact_detail {

using EP2 = cgal::ExactKernel::Point_2;
using QP2 = Pt2<mpq_class>;
using DDP2 = Pt2<DDInterval>;  // a point's certified double-double enclosure (recipe_point.h)
using IVU = CGAL::Interval_nt<false>;  // unprotected: only inside an upward-rounding scope (exact_rational.h)

// Winding increments carried by an arrangement curve: crossing the curve, directed from its
// lexicographically smaller end to its larger one, from its right side to its left side adds
// `shadow` to the number of shadows, `receiver` to the receiver's winding number and `fence` to
// that of the convex region a seeded walk stays in (WindingSeed).
struct Winding {
  int shadow = 0, receiver = 0, fence = 0;
  bool operator==(const Winding& o) const { return shadow == o.shadow && receiver == o.receiver && fence == o.fence; }
};
inline Winding operator+(const Winding& a, const Winding& b) {
  return {a.shadow + b.shadow, a.receiver + b.receiver, a.fence + b.fence};
}
inline Winding operator-(const Winding& a) { return {-a.shadow, -a.receiver, -a.fence}; }
enum class Region { Unset, Outside, Visible, Hidden };
struct FaceLabel {
  int shadow = 0, receiver = 0, fence = 0;
  Region region = Region::Unset;
  int group = -1;  // winding_faces: the face's index, then its piece's
};

// An input segment from a to b whose winding increments `w` hold when it is directed a -> b.
// Points are compared as objects first: the very same EP2 object is the same point.
// `line`: two other points of the segment's supporting line when its ends are not the best ones
// to compute with (a piece of a longer segment, cut: its ends lie exactly on the line of the
// whole one, whose points are shorter rationals); every predicate on the segment's line and
// every crossing is then computed from them.
struct WCurve {
  EP2 a, b;
  Winding w;
  std::optional<std::pair<EP2, EP2>> line;
  // Two points of the curve's line by construction (another edge's ends, say, that it is a piece
  // of), for the arrangement's incidences only: its geometry is that of its ends (or `line`).
  std::optional<std::pair<EP2, EP2>> on_line;
};

// The points, segments and exact fallbacks of one arrangement (one thread). A point is an id:
// an input object (add() numbers them first), or the crossing of two input segments' supporting
// lines, one id per (unordered) pair, numbered as the sweep finds them. A point's interval holds
// its exact value; the exact value is built only when asked for.
class WindingContext {
 public:
  struct Point {
    IVU x, y;
    int id = -1;
  };
  // An x-monotone piece of input segment `seg` between its points l < r (lexicographically);
  // the segment's supporting line is the one through its line points (its own ends, or the
  // input's `line`).
  struct Curve {
    Point l, r;
    int seg = -1;
    Winding w;
    const Winding& data() const { return w; }
  };

  // The input objects get ids in order of first appearance; a segment whose ends are equal
  // points is dropped (it bounds nothing). Returns the curves, each oriented left to right with
  // its winding increments flipped where the input ran right to left.
  std::vector<Curve> add(const std::vector<WCurve>& in);
  // The point of an object (its id, numbered like add()'s).
  Point point(const EP2& p) { return points_[std::size_t(id_of(p))]; }

  // Exactly decided predicates: interval first, exact rationals when the interval does not
  // decide. Only inside an upward-rounding scope (IVU arithmetic, see exact_rational.h).
  CGAL::Comparison_result compare_x(const Point& p, const Point& q);
  CGAL::Comparison_result compare_y(const Point& p, const Point& q);
  CGAL::Comparison_result compare_xy(const Point& p, const Point& q);
  // Orientation of p relative to segment s's supporting line, directed from its left to right end.
  CGAL::Orientation side(int s, const Point& p);
  // Orientation of (p, q, r).
  CGAL::Orientation orientation(const Point& p, const Point& q, const Point& r);
  // Compares the slopes of two non-vertical segments.
  CGAL::Comparison_result compare_slope(int s, int t);
  bool vertical(int s) const { return seg_vertical_[std::size_t(s)] != 0; }
  // The ids of two points of the line that segment s is known to lie on (its input's on_line,
  // else its line points), sorted.
  const std::array<int, 2>& line_of(int s) const { return seg_line_[std::size_t(s)]; }
  // Whether points a, b, c are collinear (in any rounding mode).
  bool collinear(int a, int b, int c);
  // The sign of the area of a ring of ids (outside the sweep's scope: it rounds to nearest for
  // the exact fallback, and sets its own upward scope for the intervals).
  int area_sign(const std::vector<int>& ring);
  // The crossing of segments s and t (not parallel), its interval within `box` (x lo, x hi, y lo, y hi).
  Point crossing(int s, int t, const std::array<double, 4>& box);

  // The exact value; outside the sweep's scope (rounding to nearest: CGAL's lazy evaluation assumes it).
  const QP2& exact(int id) { return exact_nearest(id); }
  // A certified double-double enclosure of the point, without its rational where that can be
  // avoided: its object's (recipe_point.h's enclosure_of), or for a crossing, the crossing of its
  // segments' line points' enclosures; from the exact value otherwise. Outside the sweep's scope
  // (double-double arithmetic needs rounding to nearest).
  const DDP2& enclosure(int id);
  // The point as an EP2 object (the same object for every use of the id): the input object
  // itself; for a crossing, one built from its exact value if that is known, else a lazy
  // recipe point (recipe_point.h) that computes it from the segments' end objects only if asked
  // (exact() then takes it from there). Outside the sweep's scope, as exact().
  const EP2& object(int id);
  std::size_t exact_evaluations() const { return exact_count_; }

 private:
  const QP2& exact_nearest(int id);        // assumes rounding to nearest
  const QP2& exact_here(int id);           // switches to rounding to nearest for the evaluation
  std::vector<std::optional<EP2>> objects_;
  std::vector<Point> points_;
  std::vector<std::array<int, 2>> crossing_of_;  // per id: the two segments, or (-1, -1) for an input point
  std::vector<std::optional<QP2>> exact_;
  std::vector<std::optional<DDP2>> enclosures_;  // enclosure()'s, by id (sized when first asked: the sweep is over)
  std::vector<std::array<int, 2>> seg_ends_;     // per segment: the ids of its line points, left to right
  std::vector<char> seg_vertical_;
  std::unordered_map<std::ptrdiff_t, int> by_object_;  // by the EP2's representation (CGAL::Handle::id)
  std::unordered_map<std::uint64_t, int> by_crossing_;
  // Incidences known by construction, so that a predicate on three points of one line, or on two
  // segments of one line, is answered without exact arithmetic (intervals cannot show a zero).
  // A line is the sorted pair of ids of two points on it. Each segment is known to lie on
  // seg_line_ (its input's on_line, else its line points); a crossing lies on its two segments'
  // lines; an input point on the lines recorded in on_line_ (sorted at the end of add(), searched
  // only by the exact fallbacks), and on the lines it defines.
  std::vector<std::array<int, 2>> seg_line_;
  std::vector<std::pair<int, std::array<int, 2>>> on_line_;
  bool on_line(int x, const std::array<int, 2>& L) const;
  bool known_collinear(int p, int q, int r) const;
  std::size_t exact_count_ = 0;
  int id_of(const EP2& p);
};

// One piece of the labelled arrangement (faces of one region joined across the edges between
// them): its region and its rings of point ids (its outer boundary counter-clockwise, then its
// holes clockwise).
struct WindingFace {
  Region region = Region::Unset;
  std::vector<std::vector<int>> outer, holes;
  // Per ring, per edge (from ring[k] to ring[k + 1]): the ids of its segment's line points
  // (WindingContext::line_of), a line that holds the edge.
  std::vector<std::vector<std::array<int, 2>>> outer_lines, hole_lines;
};
struct WindingFaces {
  WindingContext points;  // the ids' exact values and objects
  std::vector<WindingFace> faces;
  std::size_t curves = 0, edges = 0;  // curves given, edges of the arrangement (faces not joined)
};

// Trims the segment c to the rectangle [r0, r1] x [r2, r3]: each end that lies certainly
// outside a side while the other lies certainly inside it moves onto that side (decided in
// intervals; an undecided end stays). A moved end is a recipe point of the segment's line (its
// interval now, its rational from the segment's ends only if asked for), and the curve keeps the
// whole segment's line (WCurve::line). Only inside an upward-rounding scope (the intervals).
// r: x lo, x hi, y lo, y hi.
void trim_to_rectangle(WCurve& c, const std::array<double, 4>& r);

// A point strictly inside the fence (the region of fence winding 1: convex, so that its inside is
// connected, and holding every face of receiver winding other than 0) and on no curve, with its
// shadow winding (the number of shadows that hold it). With one, winding_faces takes the receiver
// and fence windings from the unbounded face and the shadow windings from the seed's face by a
// walk that stays inside the fence: the curves that meet no face inside it may then be left out,
// and those that reach out of it may be cut short outside it.
struct WindingSeed {
  EP2 point;
  int shadow = 0;
};

// The pieces of the arrangement of `curves`: its faces labelled by the winding numbers of a
// breadth-first walk from the unbounded face (shadow 0, receiver 0), or with a seed as said
// above: Outside where the receiver winding is 0, Visible where also the shadow winding is 0,
// Hidden elsewhere; the bounded faces of one label joined across the edges between them, each
// piece's boundary traced along the edges between labels (in the order of their first faces;
// rings from no particular vertex).
void winding_faces(const std::vector<WCurve>& curves, WindingFaces& out, const std::optional<WindingSeed>& seed = std::nullopt);

}  // namespace vkd::exact_detail
