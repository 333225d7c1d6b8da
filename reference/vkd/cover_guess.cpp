#include "vkd/cover_guess.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "vkd/split_visibility.h"

namespace vkd {

namespace {

// The average of a ring's vertices.
Vec3 centroid(const std::vector<Vec3>& ring) {
  Vec3 c{0, 0, 0};
  for (const Vec3& q : ring) c = c + (1.0 / double(ring.size())) * q;
  return c;
}

}  // namespace

std::optional<std::vector<std::size_t>> cover_guess(const GuideReceiver& r, const Vec3& v, const std::vector<Triangle>& tris,
                                                    const std::vector<std::size_t>& cands) {
  using P2 = Pt2<double>;
  const int fi = r.i, fj = r.j;
  const Vec3 &N = r.N, &A = r.A;
  const double sv = dot(N, v - A);
  if (!(std::fabs(sv) > 0)) return std::nullopt;
  const double sg = sv > 0 ? 1 : -1;
  const std::vector<Vec3>& R3 = r.ring3;
  const Vec3 c = centroid(R3);
  std::vector<Vec3> side;
  for (std::size_t e = 0; e < R3.size(); ++e) {
    Vec3 m = cross(R3[e] - v, R3[(e + 1) % R3.size()] - v);
    if (dot(m, c - v) < 0) m = -1.0 * m;
    side.push_back(m);
  }
  struct Shadow2 {
    double area2;
    std::size_t o;
    std::vector<P2> ring;
    std::array<double, 4> box;  // x lo, x hi, y lo, y hi
  };
  auto box_of = [](const std::vector<P2>& ring) {
    std::array<double, 4> b{HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    for (const P2& q : ring) b = {std::min(b[0], q[0]), std::max(b[1], q[0]), std::min(b[2], q[1]), std::max(b[3], q[1])};
    return b;
  };
  // Boxes apart by a gap: the convex polygons inside them do not meet (split_convex would leave
  // no inside part with area).
  auto apart = [](const std::array<double, 4>& a, const std::array<double, 4>& b) {
    return a[1] < b[0] || b[1] < a[0] || a[3] < b[2] || b[3] < a[2];
  };
  const std::vector<P2>& rest0 = r.ring;
  std::vector<Shadow2> sh;
  std::vector<Vec3> poly, tmp;
  for (std::size_t o : cands) {
    if (o == r.triangle) continue;
    const Triangle& T = tris[o];
    // The clips' signs at T's vertices first: a plane with every vertex on its negative side
    // leaves nothing, one with none there cuts nothing (what the clips give, up to their
    // rounding; the guide decides nothing).
    bool empty = false, cut = false;
    auto signs = [&](auto&& g) {
      int neg = 0;
      for (const Vec3& q : T) neg += g(q) < 0;
      empty = empty || neg == 3;
      cut = cut || (neg > 0 && neg < 3);
    };
    signs([&](const Vec3& q) { return sg * dot(N, q - A); });
    for (std::size_t e = 0; e < side.size() && !empty; ++e) signs([&](const Vec3& q) { return dot(side[e], q - v); });
    if (empty) continue;
    poly.assign(T.begin(), T.end());
    if (cut) {
      clip_half_space(poly, tmp, [&](const Vec3& q) { return sg * dot(N, q - A); });
      for (const Vec3& m : side) {
        if (poly.size() < 3) break;
        clip_half_space(poly, tmp, [&](const Vec3& q) { return dot(m, q - v); });
      }
      if (poly.size() < 3) continue;
    }
    std::vector<P2> pts;
    bool ok = true;
    for (const Vec3& q : poly) {
      const double gap = sv - dot(N, q - A);
      if (!(gap * sg > 0)) ok = false;
      const Vec3 p = v + (sv / gap) * (q - v);
      pts.push_back({p[fi], p[fj]});
    }
    if (!ok) continue;
    std::vector<P2> hull = convex_hull(std::move(pts));
    if (hull.size() < 3) continue;
    const double a2 = ring_area2(hull);
    if (!(a2 > 0)) continue;
    bool covers = true;  // one shadow seems to hold the whole ring: try it alone
    for (std::size_t e = 0; e < hull.size() && covers; ++e)
      for (const P2& q : rest0)
        if (cross2(hull[e], hull[(e + 1) % hull.size()], q) < 0) {
          covers = false;
          break;
        }
    if (covers) return std::vector<std::size_t>{o};
    const std::array<double, 4> hb = box_of(hull);
    sh.push_back({a2, o, std::move(hull), hb});
  }
  std::sort(sh.begin(), sh.end(), [](const Shadow2& a, const Shadow2& b) { return a.area2 > b.area2 || (a.area2 == b.area2 && a.o < b.o); });
  std::vector<std::vector<P2>> rest{rest0}, next, outside;
  const double whole = ring_area2(rest[0]);
  if (!(whole > 0)) return std::nullopt;
  std::vector<std::size_t> few;
  for (const Shadow2& S : sh) {
    next.clear();
    bool cut = false;
    for (auto& P : rest) {
      if (apart(box_of(P), S.box)) {
        next.push_back(std::move(P));
        continue;
      }
      outside.clear();
      const std::vector<P2> in = split_convex(P, S.ring, outside);
      if (in.size() >= 3 && ring_area2(in) > 0) {
        cut = true;
        for (auto& q : outside) next.push_back(std::move(q));
      } else {
        next.push_back(std::move(P));
      }
    }
    rest.swap(next);
    if (!cut) continue;
    few.push_back(S.o);
    double left = 0;
    for (const auto& P : rest) left += ring_area2(P);
    if (left <= 1e-9 * whole) {
      std::sort(few.begin(), few.end());
      return few;
    }
    if (rest.size() > kGuideMaxPieces) return std::nullopt;
  }
  return std::nullopt;
}

bool sees_some_point(const GuideReceiver& r, const Vec3& v, const std::vector<Triangle>& tris,
                     const std::vector<std::size_t>& cands) {
  constexpr double kMargin = 1e-7;
  const std::vector<Vec3>& R3 = r.ring3;
  if (R3.empty()) return false;
  const Vec3 c = centroid(R3);
  // Whether the segment v -> p certainly misses triangle T (Moller-Trumbore, with the margin).
  auto misses = [&](const Vec3& p, const Triangle& T) {
    const Vec3 d = p - v, e1 = T[1] - T[0], e2 = T[2] - T[0];
    const Vec3 pv = cross(d, e2);
    const double det = dot(e1, pv);
    const double scale = std::sqrt(dot(e1, e1) * dot(e2, e2) * dot(d, d));
    if (!(std::fabs(det) > 1e-9 * scale)) return false;  // nearly parallel: not decided here
    const Vec3 s = v - T[0], q = cross(s, e1);
    const double u = dot(s, pv) / det, w = dot(d, q) / det, t = dot(e2, q) / det;
    return t < -kMargin || t > 1 + kMargin || u < -kMargin || w < -kMargin || u + w > 1 + kMargin;
  };
  auto clear = [&](const Vec3& p) {
    for (std::size_t o : cands)
      if (o != r.triangle && !misses(p, tris[o])) return false;
    return true;
  };
  if (clear(c)) return true;
  for (const Vec3& q : R3)
    if (clear(0.5 * (c + q))) return true;
  return false;
}

}  // namespace vkd
