// recipe_point.h: Epeck points of one lazy representation each: one whose exact value comes from
// vkd's own formula (a "recipe") instead of a tree of CGAL lazy constructions, and one whose exact
// value is known. Internal to the exact reference (CGAL types).
#pragma once
#include "vkd/cgal_kernel.h"  // first: it picks CGAL's exact number type

#include <CGAL/Interval_nt.h>
#include <CGAL/Lazy.h>
#include <gmpxx.h>

#include <functional>
#include <memory>
#include <utility>

#include "vkd/polygon_integral.h"

namespace vkd::exact_detail {

using EP2 = cgal::ExactKernel::Point_2;
using QP2 = Pt2<mpq_class>;
using IVU = CGAL::Interval_nt<false>;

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
  RecipePointRep(const AT& approx, std::function<QP2()> compute)
      : CGAL::Lazy_rep<AT, ET, cgal::ExactKernel::E2A>(approx), compute_(std::move(compute)) {}
  void update_exact() const override {
    const QP2 q = compute_();
    auto* pet = new Indirect(ET(q[0], q[1]));
    this->set_at(pet);  // the approximation becomes the exact value's intervals, as CGAL's own constructions do
    this->set_ptr(pet);
    compute_ = nullptr;  // its captures (the inputs) are no longer needed
  }

 private:
  mutable std::function<QP2()> compute_;
};

/// A point's exact value as rationals (evaluating it if it is lazy; CGAL's lazy evaluation
/// assumes rounding to nearest).
inline QP2 exact_of(const EP2& p) {
  const auto& e = CGAL::exact(p);
  return QP2{mpq_class(e.x()), mpq_class(e.y())};
}

/// A point whose exact value is known: one lazy representation holding it (and its intervals, as
/// CGAL converts it), rather than a point built from two lazy coordinates, whose first exact
/// evaluation would cost three call_once (three futex system calls) for what is known already.
inline EP2 known_point(const QP2& p) {
  return EP2(EP2::Rep(cgal::ExactKernel::Exact_kernel::Point_2(p[0], p[1])));
}
inline EP2 known_point(double x, double y) { return known_point(QP2{mpq_class(x), mpq_class(y)}); }

/// The point whose coordinates lie in the intervals x and y (each must hold the exact value)
/// and whose exact value `compute` gives, when some predicate or integration asks for it.
inline EP2 recipe_point(const IVU& x, const IVU& y, std::function<QP2()> compute) {
  return EP2(EP2::Rep(new RecipePointRep(RecipePointRep::AT(x, y), std::move(compute))));
}

}  // namespace vkd::exact_detail
