// cgal_kernel.h: the one place where vkd chooses its CGAL kernels. Included only by reference/.
#pragma once
#ifndef CGAL_USE_GMPXX
#define CGAL_USE_GMPXX 1  // Epeck's exact number type is then mpq_class, vkd's rational type
#endif
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace vkd::cgal {
/// Exact constructions (lazy, with mpq_class underneath): 2-D Boolean operations on shadows.
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
/// Exact predicates on double inputs: the AABB tree and point-to-point visibility tests (inputs
/// are doubles, so every orientation test on them is decided exactly).
using InputKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
}  // namespace vkd::cgal
