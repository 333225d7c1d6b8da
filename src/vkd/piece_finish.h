// piece_finish.h: a piece's kernel integral F and area from its ring integrals, the one formula of
// the exact (reference/vkd/exact_piece.h), double-double (closed_form.cpp) and double
// (float_split.cpp) paths.
#pragma once
#include <array>
#include <cmath>

#include "vkd/geometry.h"
#include "vkd/plane_frame.h"
#include "vkd/polygon_integral.h"

namespace vkd {

/// (3/4)^3 = 27/64, the kernel's constant factor, which the ring integrals leave out.
template <class T>
T kernel_constant() {
  return T(27) / T(64);
}

/// The area element |N| / |N_k| of a frame (projection coordinates to the plane).
/// \warning a square root, rounded to T: for floating-point T only (exact paths keep |N| as a
/// root: ScaledNorm).
template <class T>
T area_element(const PlaneFrame<T>& f) {
  using std::abs;
  using std::sqrt;
  return sqrt(dot3(f.N, f.N)) / abs(f.N[f.k]);
}

/// c |v| with the root unevaluated: the exact area element is ScaledNorm{1 / |N_k|, N}.
template <class T>
struct ScaledNorm {
  T coef;
  std::array<T, 3> v;
};
template <class T>
ScaledNorm<T> operator*(const T& a, const ScaledNorm<T>& s) {
  return {T(a * s.coef), s.v};
}
template <class T>
ScaledNorm<T> operator*(const ScaledNorm<T>& s, const T& a) {
  return {T(s.coef * a), s.v};
}
/// The exact area element of a frame: 1 / |N_k| times the root |N|.
template <class T>
ScaledNorm<T> exact_area_element(const PlaneFrame<T>& f) {
  return {T(1) / (f.N[f.k] < T(0) ? T(-f.N[f.k]) : f.N[f.k]), f.N};
}

template <class V>
struct PieceValues {
  V factor, area;  ///< F = (27/64) kernel elem (area units), area elem
};

/// F and area of a piece: its ring integrals (kernel without the constant and area, in projection
/// coordinates) times the area element `elem` (area_element() or exact_area_element()), in this
/// order: kernel * elem * 27/64 and area * elem.
template <class T, class E>
auto finish_piece(const RingIntegral<T>& ri, const E& elem) -> PieceValues<decltype(ri.kernel * elem)> {
  return {ri.kernel * elem * kernel_constant<T>(), ri.area * elem};
}

}  // namespace vkd
