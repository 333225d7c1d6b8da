// recipe_point.h: an Epeck point whose exact value comes from vkd's own formula (a "recipe")
// instead of a tree of CGAL lazy constructions. Internal to the exact reference (CGAL types).
#pragma once
#include "vkd/cgal_kernel.h"  // first: it picks CGAL's exact number type

#include <CGAL/Interval_nt.h>
#include <CGAL/Lazy_exact_nt.h>
#include <gmpxx.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <utility>

#include "vkd/polygon_integral.h"

namespace vkd::exact_detail {

using EP2 = cgal::ExactKernel::Point_2;
using QP2 = Pt2<mpq_class>;
using IVU = CGAL::Interval_nt<false>;

/// The exact value of a point, computed once by `compute` (an exact rational formula on exact
/// inputs, in any rounding mode) when the first coordinate asks for it; thread-safe like CGAL's
/// own lazy numbers (one evaluation), by double-checked locking rather than std::call_once, whose
/// glibc implementation makes a futex system call at the end of every first call (2,357 of the
/// 14,122 futex calls of the bench's three Sponza centroid queries; CGAL's own lazy numbers make
/// the others).
class PointRecipe {
 public:
  explicit PointRecipe(std::function<QP2()> compute) : compute_(std::move(compute)) {}
  const QP2& value() {
    if (!done_.load(std::memory_order_acquire)) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!done_.load(std::memory_order_relaxed)) {
        value_ = compute_();
        compute_ = nullptr;  // its captures (the inputs) are no longer needed
        done_.store(true, std::memory_order_release);
      }
    }
    return value_;
  }

 private:
  std::atomic<bool> done_{false};
  std::mutex mutex_;
  std::function<QP2()> compute_;
  QP2 value_;
};

/// One coordinate of a recipe's point as a CGAL lazy number: its interval now, its exact value
/// (the recipe's) on demand.
class RecipeCoordinate final : public CGAL::Lazy_exact_nt_rep<mpq_class> {
 public:
  RecipeCoordinate(const CGAL::Interval_nt<false>& i, std::shared_ptr<PointRecipe> r, int c)
      : CGAL::Lazy_exact_nt_rep<mpq_class>(i), recipe_(std::move(r)), c_(c) {}
  void update_exact() const override {
    auto* pet = new typename CGAL::Lazy_exact_nt_rep<mpq_class>::Indirect(recipe_->value()[c_]);
    this->keep_at(pet);  // the interval given stays: it holds the exact value
    this->set_ptr(pet);
    recipe_.reset();
  }

 private:
  mutable std::shared_ptr<PointRecipe> recipe_;
  int c_;
};

/// A point's exact value as rationals (evaluating it if it is lazy; CGAL's lazy evaluation
/// assumes rounding to nearest).
inline QP2 exact_of(const EP2& p) {
  const auto& e = CGAL::exact(p);
  return QP2{mpq_class(e.x()), mpq_class(e.y())};
}

/// The point whose coordinates lie in the intervals x and y (each must hold the exact value)
/// and whose exact value `compute` gives, when some predicate or integration asks for it.
inline EP2 recipe_point(const IVU& x, const IVU& y, std::function<QP2()> compute) {
  using EFT = cgal::ExactKernel::FT;
  auto r = std::make_shared<PointRecipe>(std::move(compute));
  return EP2(EFT(new RecipeCoordinate(x, r, 0)), EFT(new RecipeCoordinate(y, r, 1)));
}

}  // namespace vkd::exact_detail
