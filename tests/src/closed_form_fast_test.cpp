// Tests of the fast closed form (closed_form_fast.h) against the exact reference's full factor of
// one triangle: random triangles around a unit box (mostly inside, some clipped), anisotropic and
// far-away boxes, slivers, triangles next to and on box faces, and every triangle of cases/stiff/.
// Where the fast path answers it must be within its proved bound (2^-44 = 5.7e-14) of the exact
// value; closed_form_full (fast path or the double-double fallback) within 1e-12 everywhere.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "../test_util.h"
#include "vkd/case.h"
#include "vkd/closed_form.h"
#include "vkd/closed_form_fast.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

struct Exact {
  double factor, area;
};
Exact exact_of(const Triangle& t, const KernelBox& k, const Vec3& x) {
  const Scene s = vkd::test::soup({t});
  ExactReference ref(s);
  const ExactQueryResult r = ref.query(k, x, std::nullopt, {}, {});
  return {r.full.factor.to_double(), r.full.area.to_double()};
}

double rel(double got, double want) {
  return want == 0 ? (got == 0 ? 0 : INFINITY) : std::fabs(got - want) / std::fabs(want);
}

struct Tally {
  int piece = 0, empty = 0, undecided = 0;
  double worst = 0;  ///< the fast path's largest relative error against the exact value
};
// the proved bound, plus the rounding of the exact value to double
constexpr double kTol = kFastClosedFormBound + 0x1p-52;

/// The fast path on one triangle against the exact value; closed_form_full within `tol_full`.
void check_triangle(const Triangle& t, const KernelBox& k, const Vec3& x, Tally& n, double tol_full = 1e-13) {
  const Exact ex = exact_of(t, k, x);
  double f = -1, a = -1;
  const FastPiece r = fast_closed_form_piece(t, k, x, f, a);
  const ClosedForm cf = closed_form_full({t}, k, x);
  CAPTURE(t[0][0], t[0][1], t[0][2], t[1][0], t[1][1], t[1][2], t[2][0], t[2][1], t[2][2]);
  CAPTURE(k.h[0], k.h[1], k.h[2], x[0], x[1], x[2]);
  CAPTURE(int(r), f, a, ex.factor, ex.area, cf.full, cf.area);
  if (r == FastPiece::Piece) {
    ++n.piece;
    CHECK(rel(f, ex.factor) <= kTol);
    CHECK(rel(a, ex.area) <= kTol);
    n.worst = std::max({n.worst, rel(f, ex.factor), rel(a, ex.area)});
  } else if (r == FastPiece::Empty) {
    ++n.empty;
    CHECK(ex.area == 0);
    CHECK(f == 0);
  } else {
    ++n.undecided;
  }
  CHECK(rel(cf.full, ex.factor) <= tol_full);
  CHECK(rel(cf.area, ex.area) <= tol_full);
}

}  // namespace

TEST_CASE("fast closed form: random triangles near a unit box against the exact factor", "[closed_form][fast]") {
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> u(-1, 1);
  const KernelBox k{{1, 1, 1}};
  Tally n;
  for (int it = 0; it < 400; ++it) {
    // as the benchmark: mostly inside, about one in ten clipped by one or more faces
    const Vec3 o{0.8 * u(g), 0.8 * u(g), 0.8 * u(g)};
    const double s = it % 4 == 0 ? 1.5 : 0.3;  // every fourth one bigger: clipped by several faces
    Triangle t;
    for (auto& v : t) v = o + Vec3{s * u(g), s * u(g), s * u(g)};
    check_triangle(t, k, {0, 0, 0}, n);
  }
  INFO("fast " << n.piece << ", empty " << n.empty << ", undecided " << n.undecided << ", worst " << n.worst);
  CHECK(n.piece >= 360);  // the fast path answers nearly always on such triangles
}

TEST_CASE("fast closed form: anisotropic, far-away and tiny or huge boxes", "[closed_form][fast]") {
  std::mt19937_64 g(14);
  std::uniform_real_distribution<double> u(-1, 1);
  Tally n;
  for (int it = 0; it < 200; ++it) {
    KernelBox k;
    const double scale = std::pow(10.0, double(int(g() % 21)) - 10);  // h from 1e-10 to 1e10
    for (int m = 0; m < 3; ++m) k.h[m] = scale * std::pow(10.0, 3 * u(g));  // axis ratios up to 1e6
    const double far = it % 2 ? std::pow(10.0, double(int(g() % 9))) : 0;  // |x| / h up to 1e8
    Vec3 x, o;
    for (int m = 0; m < 3; ++m) {
      x[m] = far * k.h[m] * u(g);
      o[m] = x[m] + 0.8 * k.h[m] * u(g);
    }
    Triangle t;
    for (auto& v : t)
      for (int m = 0; m < 3; ++m) v[m] = o[m] + 0.6 * k.h[m] * u(g);
    check_triangle(t, k, x, n);
  }
  INFO("fast " << n.piece << ", empty " << n.empty << ", undecided " << n.undecided << ", worst " << n.worst);
  CHECK(n.piece >= 150);
}

TEST_CASE("fast closed form: slivers, faces and near-face floors", "[closed_form][fast]") {
  const KernelBox k{{0.5, 0.25, 1}};
  Tally n;
  // slivers of aspect 1e12 and 1e6 (flat and tilted), through the box and inside it
  for (double w : {1e-12, 1e-6})
    for (double tilt : {0.0, 0.3}) {
      check_triangle({{{-0.4, -0.1, 0.1}, {0.4, -0.1 + w, 0.1 + tilt}, {0.4, -0.1 + 2 * w, 0.1 + tilt * (1 + w)}}}, k,
                     {0, 0, 0}, n);
      check_triangle({{{-3, -0.1, 0.1}, {3, -0.1 + w, 0.1 + tilt}, {3, -0.1 + 2 * w, 0.1 + tilt * (1 + w)}}}, k,
                     {0, 0, 0}, n);
    }
  // floors at distances 2^-d from the face z = h (inside), on it, and just outside
  for (int d : {1, 10, 26, 40, 52})
    for (double sgn : {-1.0, 0.0, 1.0}) {
      const double z = 1 + sgn * std::ldexp(1.0, -d);
      check_triangle({{{-0.3, -0.2, z}, {0.4, -0.1, z}, {0.1, 0.2, z}}}, k, {0, 0, 0}, n);
      check_triangle({{{-3, -2, z}, {4, -1, z}, {1, 2, z}}}, k, {0, 0, 0}, n);
      // tilted: crosses the face z = h inside the box's footprint
      check_triangle({{{-0.3, -0.2, z - 0.1}, {0.4, -0.1, z + 0.1}, {0.1, 0.2, z}}}, k, {0, 0, 0}, n);
    }
  // edges and vertices exactly on box faces and corners; a triangle in a face
  check_triangle({{{-0.5, -0.25, 0}, {0.5, -0.25, 0}, {0, 0.25, 0.5}}}, k, {0, 0, 0}, n);
  check_triangle({{{0.5, -0.25, -1}, {0.5, 0.25, -1}, {0.5, 0, 1}}}, k, {0, 0, 0}, n);
  check_triangle({{{-0.5, -0.25, -1}, {0.5, 0.25, 1}, {0.2, -0.1, 0.3}}}, k, {0, 0, 0}, n);
  check_triangle({{{-2, -2, 0.3}, {2, -2, 0.3}, {0, 3, 0.3}}}, k, {0, 0, 0}, n);  // a plane through the box
  // far away: x at 1e6 .. 1e8 with small boxes
  for (double far : {1e6, 1e7, 1e8}) {
    const KernelBox kk{{1e-3, 2e-3, 5e-4}};
    const Vec3 x{far, -far / 3, far / 7};
    check_triangle({{{far - 5e-4, -far / 3 - 1e-3, far / 7}, {far + 2e-3, -far / 3 + 5e-4, far / 7 + 1e-4},
                     {far, -far / 3 + 3e-3, far / 7 - 3e-4}}},
                   kk, x, n);
  }
  INFO("fast " << n.piece << ", empty " << n.empty << ", undecided " << n.undecided << ", worst " << n.worst);
  CHECK(n.piece >= 10);
}

TEST_CASE("fast closed form: every triangle of cases/stiff", "[closed_form][fast][stiff]") {
  Tally n;
  for (const auto& e : std::filesystem::directory_iterator(std::string(VKD_SOURCE_DIR) + "/cases/stiff")) {
    if (e.path().extension() != ".json") continue;
    const Case c = load_case(e.path().string());
    INFO(e.path().filename().string());
    for (const Query& q : c.queries)
      for (const Triangle& t : c.scene.triangles) check_triangle(t, c.kernel, q.x, n, 1e-12);
  }
  INFO("fast " << n.piece << ", empty " << n.empty << ", undecided " << n.undecided << ", worst " << n.worst);
  CHECK(n.piece + n.empty + n.undecided > 80);
}
