// recipe_point.h: Epeck points of one lazy representation each: one whose exact value comes from
// vkd's own formula (a "recipe") instead of a tree of CGAL lazy constructions, and one whose exact
// value is known. Internal to the exact reference (CGAL types).
#pragma once
#include "vkd/cgal_kernel.h"  // first: it picks CGAL's exact number type

#include <CGAL/FPU.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Lazy.h>
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <utility>

#include "vkd/exact_piece.h"  // DDInterval, dd_interval
#include "vkd/polygon_integral.h"
#include "vkd/rational_interval.h"

namespace vkd::exact_detail {

using EP2 = cgal::ExactKernel::Point_2;
using QP2 = Pt2<mpq_class>;
using IVU = CGAL::Interval_nt<false>;
using DDP2 = Pt2<DDInterval>;

/// The interval i intersected with the smallest double interval around the enclosure d (its ends
/// rounded outward). Both hold the exact value.
inline IVU narrowed_interval(const IVU& i, const DDInterval& d) {
  const DD& m = d.mid();
  double lo, hi;
  {
    // Rounded upward: hi = m.hi + (m.lo + r) >= the enclosure's upper end, and
    // -lo = -m.hi + (r - m.lo) >= minus its lower end. (m.hi, m.lo: hi + lo exactly.)
    CGAL::Protect_FPU_rounding<true> upward;
    const volatile double mh = m.hi, ml = m.lo, r = d.rad();  // (no constant folding across the mode switch)
    hi = mh + (ml + r);
    lo = -(-mh + (r - ml));
  }
  lo = std::max(lo, i.inf()), hi = std::min(hi, i.sup());
  return lo <= hi ? IVU(lo, hi) : i;
}

/// An Epeck point's lazy representation whose exact value comes from a recipe: the interval
/// point given now, the recipe's rational point when some predicate or integration asks for it
/// (once, under the std::call_once of CGAL's Lazy_rep, thread-safe like CGAL's own lazy objects).
/// One representation for the point, not one per coordinate under a point built from them: an
/// evaluation costs one call_once (glibc makes a futex system call on every first call) and one
/// exact point, where a point of two lazy coordinates cost three of each.
class RecipePointRep final : public CGAL::Lazy_rep<cgal::ExactKernel::Approximate_kernel::Point_2,
                                                   cgal::ExactKernel::Exact_kernel::Point_2, cgal::ExactKernel::E2A> {
 public:
  using AT = cgal::ExactKernel::Approximate_kernel::Point_2;
  using ET = cgal::ExactKernel::Exact_kernel::Point_2;
  RecipePointRep(const AT& approx, std::function<QP2()> compute, std::function<bool(DDP2&)> enclose = nullptr)
      : CGAL::Lazy_rep<AT, ET, cgal::ExactKernel::E2A>(approx), compute_(std::move(compute)), enclose_(std::move(enclose)) {}
  /// The point's certified double-double enclosure from its maker's second recipe (no rational),
  /// into `out`; false when there is none or it does not separate a divisor from zero. While the
  /// point is not yet evaluated, its intervals are narrowed to the enclosure's (they hold the
  /// exact value, so every later filter is still sound, and decides more often).
  /// Not thread-safe while the point is lazy: for the thread that works on the point's receiver.
  bool enclose(DDP2& out) const {
    if (!enclose_ || !enclose_(out)) return false;
    if (this->is_lazy()) {
      const IVU x = narrowed_interval(this->at.x(), out[0]), y = narrowed_interval(this->at.y(), out[1]);
      this->at = AT(x, y);
    }
    return true;
  }

  void update_exact() const override {
    const QP2 q = compute_();
    auto* pet = new Indirect(ET(q[0], q[1]));
    this->set_at(pet);  // the approximation becomes the exact value's intervals, as CGAL's own constructions do
    this->set_ptr(pet);
    compute_ = nullptr;  // its captures (the inputs) are no longer needed
  }

 private:
  mutable std::function<QP2()> compute_;
  const std::function<bool(DDP2&)> enclose_;  // never cleared (enclose() may follow an evaluation)
};

namespace recipe_detail {
// The representation a point handle refers to (CGAL::Handle keeps it protected; a pointer to the
// member, taken in a derived class, reads it from any handle).
struct RepOf : CGAL::Handle {
  static CGAL::Rep* CGAL::Handle::*member() { return &RepOf::PTR; }
};
}  // namespace recipe_detail

/// A certified double-double enclosure of a point: its recipe's when it is a recipe point with
/// one that succeeds (no rational), else from its exact value (evaluating it).
inline DDP2 enclosure_of(const EP2& p) {
  const CGAL::Rep* rep = static_cast<const CGAL::Handle&>(p).*recipe_detail::RepOf::member();
  DDP2 out;
  if (const auto* r = dynamic_cast<const RecipePointRep*>(rep))
    if (r->enclose(out)) return out;
  const auto& e = CGAL::exact(p);
  return {dd_interval(mpq_class(e.x())), dd_interval(mpq_class(e.y()))};
}

/// The crossing of the lines a0 a1 and b0 b1 from enclosures of their points: a0 + t (a1 - a0)
/// with t = ((b0 - a0) x (b1 - b0)) / ((a1 - a0) x (b1 - b0)); false when the divisor's
/// enclosure is not clear of zero.
inline bool crossing_enclosure(const DDP2& a0, const DDP2& a1, const DDP2& b0, const DDP2& b1, DDP2& out) {
  const DDInterval dax = a1[0] - a0[0], day = a1[1] - a0[1], dbx = b1[0] - b0[0], dby = b1[1] - b0[1];
  const DDInterval den = dax * dby - day * dbx, num = (b0[0] - a0[0]) * dby - (b0[1] - a0[1]) * dbx;
  DDInterval t;
  if (!divide(num, den, t)) return false;
  out = {a0[0] + t * dax, a0[1] + t * day};
  return true;
}

/// A point's exact value as rationals (evaluating it if it is lazy; CGAL's lazy evaluation
/// assumes rounding to nearest).
inline QP2 exact_of(const EP2& p) {
  const auto& e = CGAL::exact(p);
  return QP2{mpq_class(e.x()), mpq_class(e.y())};
}

/// A point whose exact value is known: one lazy representation holding it (and its intervals, as
/// CGAL converts it), rather than a point built from two lazy coordinates, whose first exact
/// evaluation would cost three call_once (three futex system calls) for what is known already.
/// Its intervals are rational_interval's (the point itself for a double, else one ulp around the
/// truncated double), not CGAL's conversion by MPFR (1.5% of a query's time): filters only.
inline EP2 known_point(const QP2& p) {
  using Rep0 = CGAL::Lazy_rep_0<RecipePointRep::AT, RecipePointRep::ET, cgal::ExactKernel::E2A>;
  return EP2(EP2::Rep(new Rep0(RecipePointRep::AT(rational_interval(p[0]), rational_interval(p[1])),
                               RecipePointRep::ET(p[0], p[1]))));
}
inline EP2 known_point(double x, double y) {
  using Rep0 = CGAL::Lazy_rep_0<RecipePointRep::AT, RecipePointRep::ET, cgal::ExactKernel::E2A>;
  return EP2(EP2::Rep(new Rep0(RecipePointRep::AT(IVU(x), IVU(y)), RecipePointRep::ET(mpq_class(x), mpq_class(y)))));
}

/// The point whose coordinates lie in the intervals x and y (each must hold the exact value)
/// and whose exact value `compute` gives, when some predicate or integration asks for it.
/// `enclose`, if given, makes the same point's certified double-double enclosure (no rational).
inline EP2 recipe_point(const IVU& x, const IVU& y, std::function<QP2()> compute, std::function<bool(DDP2&)> enclose = nullptr) {
  return EP2(EP2::Rep(new RecipePointRep(RecipePointRep::AT(x, y), std::move(compute), std::move(enclose))));
}

}  // namespace vkd::exact_detail
