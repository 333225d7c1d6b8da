#include "vkd/cover_check.h"

#include <CGAL/Interval_nt.h>

#include "vkd/rational_interval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

namespace vkd {

namespace {

using Q = mpq_class;
using Q3 = std::array<Q, 3>;
// Certified (outward-rounded) interval arithmetic, a filter only. Unprotected: every operation
// assumes rounding towards +infinity, which CoverCheck::subtract sets once for all of its work
// (CGAL::Protect_FPU_rounding); nothing else computes in double in between.
using IV = CGAL::Interval_nt<false>;
using IV3 = std::array<IV, 3>;

IV iv(const Q& q) { return rational_interval(q); }
IV3 iv3(const Vec3& p) { return {IV(p[0]), IV(p[1]), IV(p[2])}; }
Q3 q3(const Vec3& p) { return {Q(p[0]), Q(p[1]), Q(p[2])}; }
// The sign of an interval when it is certain (2 otherwise).
int sign_of(const IV& x) {
  if (x.inf() > 0) return 1;
  if (x.sup() < 0) return -1;
  if (x.inf() == 0 && x.sup() == 0) return 0;
  return 2;
}

// sign det[b - a, c - a, d - a] for double points, exactly (interval, then rationals).
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const IV3 A = iv3(a);
  const IV s = dot3(cross3(sub3(iv3(b), A), sub3(iv3(c), A)), sub3(iv3(d), A));
  const int r = sign_of(s);
  if (r != 2) return r;
  const Q3 qa = q3(a);
  return sgn(dot3(cross3(sub3(q3(b), qa), sub3(q3(c), qa)), sub3(q3(d), qa)));
}

// A line a p_i + b p_j + c = 0 in the receiver frame's projection coordinates; its positive side
// is the one a half-plane keeps. Coefficients as intervals at once, exactly on demand (from the
// plane n . p + d = 0 traced on the frame, times `sign`, or given).
struct Line {
  IV a, b, c;
  std::array<int, 3> keys{-1, -1, -1};  // scene points the line passes through
  int line_key = -1;                     // lines with one key are one line (see Impl::line_key)
  std::array<Vec3, 3> plane{};           // the plane's three points (its exact coefficients come from them)
  int sign = 1;
  // A ring edge p -> q instead (its coefficients from those two rational points; the ring
  // outlives the check).
  const Pt2<Q>* ring_edge[2] = {nullptr, nullptr};
  // The exact coefficients (a, b, c), once known: behind a pointer, so that a line whose signs
  // the intervals decide never initializes a rational, and moving a line moves no rational.
  mutable std::unique_ptr<std::array<Q, 3>> q;
};

}  // namespace

struct CoverCheck::Impl {
  const PlaneFrame<Q>& f;
  Vec3 v;
  IV alpha, beta, gamma;
  IV3 Ni, Ai;
  std::vector<Line> lines;
  std::vector<std::vector<int>> pieces;  // convex cycles of line indices, each with area
  // A handful of keys per check: linear searches beat trees here.
  std::vector<std::pair<Vec3, int>> point_keys;
  std::vector<std::pair<std::pair<Vec3, Vec3>, int>> cut_keys;
  std::vector<std::pair<std::pair<int, std::array<Vec3, 3>>, int>> line_keys;
  int next_key = 0;
  template <class K>
  static int find_or_add(std::vector<std::pair<K, int>>& keys, const K& k, int& next) {
    for (const auto& e : keys)
      if (e.first == k) return e.second;
    keys.emplace_back(k, next);
    return next++;
  }

  Impl(const PlaneFrame<Q>& frame, const Vec3& viewpoint) : f(frame), v(viewpoint) {
    alpha = iv(f.alpha), beta = iv(f.beta), gamma = iv(f.gamma);
    for (int m = 0; m < 3; ++m) Ni[std::size_t(m)] = iv(f.N[std::size_t(m)]), Ai[std::size_t(m)] = iv(f.A[std::size_t(m)]);
  }

  int add(Line L) {
    lines.push_back(std::move(L));
    return int(lines.size()) - 1;
  }

  // The side of the receiver's plane of a double point: sign N . (p - A), exactly.
  int side(const Vec3& p) const {
    const int r = sign_of(dot3(Ni, sub3(iv3(p), Ai)));
    return r != 2 ? r : sgn(f.side(q3(p)));
  }

  // Keys name points of the receiver's plane: the central projection from v of a scene vertex
  // (the vertex itself when it lies on the plane), and the point where the line of a scene edge
  // meets the plane (that end when one end lies on the plane; none when both do). Equal keys name
  // one point. A point at infinity (a projection parallel to the plane) can only be shared by
  // parallel lines, which are never consecutive on a piece.
  int point_key(const Vec3& w) { return find_or_add(point_keys, w, next_key); }
  int cut_key(const Vec3& a, int sa, const Vec3& b, int sb) {
    if (sa == 0 && sb == 0) return -1;
    if (sa == 0) return point_key(a);
    if (sb == 0) return point_key(b);
    return find_or_add(cut_keys, a < b ? std::make_pair(a, b) : std::make_pair(b, a), next_key);
  }

  // Line keys name lines: the line through two scene points of the receiver's plane (a ring edge,
  // the trace of a triangle with two vertices there, or of the plane through v and such an edge);
  // the trace of the plane through v and a scene edge; the trace of a triangle's plane. Equal keys
  // name one line (the construction is the same), whatever the orientation.
  enum LineKind { kOnPlane, kThroughV, kTrianglePlane };
  int line_key(LineKind kind, std::array<Vec3, 3> pts) {
    std::sort(pts.begin(), pts.begin() + (kind == kTrianglePlane ? 3 : 2));
    if (kind != kTrianglePlane) pts[2] = Vec3{0, 0, 0};
    int next = int(line_keys.size());
    return find_or_add(line_keys, std::make_pair(int(kind), pts), next);
  }
  int on_plane_line(const Vec3& a, const Vec3& b) { return line_key(kOnPlane, {a, b, Vec3{}}); }

  // The trace (plane_trace) of the plane through p, q, r (n = (q - p) x (r - p), d = -n . p), times `sign`, as
  // intervals; the exact coefficients wait until a sign needs them (exact()).
  Line plane_line(const Vec3& p, const Vec3& q, const Vec3& r, int sign) const {
    const IV3 P = iv3(p);
    const IV3 n = cross3(sub3(iv3(q), P), sub3(iv3(r), P));
    const IV d = -dot3(n, P);
    Line L;
    const std::array<IV, 3> t = plane_trace(n, d, IV(double(sign)), f.i, f.j, f.k, alpha, beta, gamma);
    L.a = t[0], L.b = t[1], L.c = t[2];
    L.plane = {p, q, r};
    L.sign = sign;
    return L;
  }
  const std::array<Q, 3>& exact(int id) const {
    const Line& L = lines[std::size_t(id)];
    if (!L.q && L.ring_edge[0]) {
      const Pt2<Q> &p = *L.ring_edge[0], &q = *L.ring_edge[1];
      const Q la = p[1] - q[1], lb = q[0] - p[0];
      L.q = std::make_unique<std::array<Q, 3>>(std::array<Q, 3>{la, lb, Q(-(la * p[0] + lb * p[1]))});
    } else if (!L.q) {
      const Q3 p = q3(L.plane[0]);
      const Q3 n = cross3(sub3(q3(L.plane[1]), p), sub3(q3(L.plane[2]), p));
      const Q d = -dot3(n, p);
      L.q = std::make_unique<std::array<Q, 3>>(plane_trace(n, d, Q(L.sign), f.i, f.j, f.k, f.alpha, f.beta, f.gamma));
    }
    return *L.q;
  }

  static bool has(const Line& L, int key) { return key >= 0 && (L.keys[0] == key || L.keys[1] == key || L.keys[2] == key); }

  // The sign of line h at the meeting point of lines a and b (consecutive on a piece: they meet
  // in exactly one point).
  int sign_at(int a, int b, int h) const {
    if (h == a || h == b) return 0;
    const Line &A = lines[std::size_t(a)], &B = lines[std::size_t(b)], &H = lines[std::size_t(h)];
    if (H.line_key >= 0 && (H.line_key == A.line_key || H.line_key == B.line_key)) return 0;  // h is a or b
    for (int key : A.keys)
      if (has(B, key) && has(H, key)) return 0;  // the meeting point is that scene point, on h
    // det[A; B; H] expanded along H's row.
    const IV D = A.a * B.b - A.b * B.a;
    const IV det = H.a * (A.b * B.c - A.c * B.b) - H.b * (A.a * B.c - A.c * B.a) + H.c * D;
    const int sd = sign_of(D), s3 = sign_of(det);
    if (sd != 2 && sd != 0 && s3 != 2) return sd * s3;
    const std::array<Q, 3> &EA = exact(a), &EB = exact(b), &EH = exact(h);
    const Q De = EA[0] * EB[1] - EA[1] * EB[0];
    if (sgn(De) == 0) throw std::logic_error("cover_check: two consecutive lines of a piece are parallel");
    const Q d3 = EH[0] * (EA[1] * EB[2] - EA[2] * EB[1]) - EH[1] * (EA[0] * EB[2] - EA[2] * EB[0]) + EH[2] * De;
    return sgn(d3) * sgn(De);
  }

  // The parts of the convex piece P on the positive (`in`) and negative (`out`) sides of line h,
  // each left empty when it has no area.
  void clip(const std::vector<int>& P, int h, std::vector<int>& in, std::vector<int>& out) const {
    const std::size_t n = P.size();
    std::array<int, 16> s_small;  // the vertices' signs: on the stack for small pieces
    std::vector<int> s_big(n > s_small.size() ? n : 0);
    int* s = n > s_small.size() ? s_big.data() : s_small.data();
    bool pos = false, neg = false;
    for (std::size_t e = 0; e < n; ++e) {  // vertex e: lines e - 1 and e
      s[e] = sign_at(P[(e + n - 1) % n], P[e], h);
      pos = pos || s[e] > 0;
      neg = neg || s[e] < 0;
    }
    if (!neg || !pos) {  // on one closed side: that side keeps it whole (if it has a vertex inside)
      if (pos) in = P;
      if (neg) out = P;
      return;
    }
    // Sutherland-Hodgman on the cycle of lines: each kept vertex gives its outgoing line, and the
    // boundary follows h from where it leaves the kept side to where it comes back. (No edge lies
    // on h: both sides have vertices strictly off it.)
    auto side_of = [&](int sg, std::vector<int>& res) {
      for (std::size_t e = 0; e < n; ++e) {
        const int se = sg * s[e], sn = sg * s[(e + 1) % n];
        if (se > 0) {
          res.push_back(P[e]);
          if (sn < 0) res.push_back(h);  // edge e leaves: the vertex (P[e], h) opens h
        } else if (se == 0) {
          res.push_back(sn < 0 ? h : P[e]);  // on h: the boundary goes on along h or along edge e
        } else if (sn > 0) {
          res.push_back(P[e]);  // edge e comes back: the vertex (h, P[e]) opens edge e
        }
      }
    };
    side_of(1, in);
    side_of(-1, out);
  }
};

CoverCheck::CoverCheck(const PlaneFrame<Q>& frame, const std::vector<Pt2<Q>>& ring, const std::vector<Vec3>& ring_points,
                       const Vec3& v)
    : impl_(std::make_unique<Impl>(frame, v)) {
  const std::size_t n = ring.size();
  impl_->lines.reserve(n + 4 * 8);  // the ring's lines, then four per occluder
  std::vector<int> piece;
  CGAL::Protect_FPU_rounding<true> upward;  // the intervals' rounding mode, restored on return
  std::array<std::array<IV, 2>, 8> small;   // the ring's points as intervals (on the stack when few)
  std::vector<std::array<IV, 2>> big(n > small.size() ? n : 0);
  std::array<IV, 2>* P = n > small.size() ? big.data() : small.data();
  for (std::size_t e = 0; e < n; ++e) P[e] = {iv(ring[e][0]), iv(ring[e][1])};
  for (std::size_t e = 0; e < n; ++e) {
    const std::array<IV, 2> &p = P[e], &q = P[(e + 1) % n];
    Line L;  // the interior, on the left of p -> q (counter-clockwise), is positive
    // a = p_j - q_j, b = q_i - p_i, c = -(a p_i + b p_j): intervals that hold the exact
    // coefficients, which wait until a sign needs them (exact()).
    L.a = p[1] - q[1], L.b = q[0] - p[0];
    L.c = -(L.a * p[0] + L.b * p[1]);
    L.ring_edge[0] = &ring[e], L.ring_edge[1] = &ring[(e + 1) % n];
    if (ring_points.size() == n) {
      L.keys = {impl_->point_key(ring_points[e]), impl_->point_key(ring_points[(e + 1) % n]), -1};
      L.line_key = impl_->on_plane_line(ring_points[e], ring_points[(e + 1) % n]);
    }
    piece.push_back(impl_->add(std::move(L)));
  }
  if (n >= 3) impl_->pieces.push_back(std::move(piece));
}

CoverCheck::~CoverCheck() = default;

bool CoverCheck::empty() const { return impl_->pieces.empty(); }
std::size_t CoverCheck::pieces() const { return impl_->pieces.size(); }

bool CoverCheck::subtract(const Triangle& T, std::size_t max_pieces) {
  CGAL::Protect_FPU_rounding<true> upward;  // the intervals' rounding mode, restored on return
  Impl& I = *impl_;
  const Vec3& v = I.v;
  // The exact engine's rules: a triangle with no area, one whose plane contains v, one coplanar
  // with the receiver hide nothing.
  {
    const IV3 n = cross3(sub3(iv3(T[1]), iv3(T[0])), sub3(iv3(T[2]), iv3(T[0])));
    bool zero = true;
    for (const IV& c : n) zero = zero && sign_of(c) != 1 && sign_of(c) != -1;
    if (zero) {
      const Q3 nq = cross3(sub3(q3(T[1]), q3(T[0])), sub3(q3(T[2]), q3(T[0])));
      if (nq[0] == 0 && nq[1] == 0 && nq[2] == 0) return true;
    }
  }
  const int ov = orient3d(T[0], T[1], T[2], v);
  if (ov == 0) return true;
  const int os[3] = {I.side(T[0]), I.side(T[1]), I.side(T[2])};
  if (os[0] == 0 && os[1] == 0 && os[2] == 0) return true;
  std::array<int, 4> h;
  for (int k = 0; k < 3; ++k) {  // through v and edge (k, k+1); T's third vertex on the positive side
    const int l = (k + 1) % 3, m = (k + 2) % 3;
    Line L = I.plane_line(v, T[std::size_t(k)], T[std::size_t(l)], orient3d(v, T[std::size_t(k)], T[std::size_t(l)], T[std::size_t(m)]));
    L.keys = {I.point_key(T[std::size_t(k)]), I.point_key(T[std::size_t(l)]), I.cut_key(T[std::size_t(k)], os[k], T[std::size_t(l)], os[l])};
    L.line_key = os[k] == 0 && os[l] == 0 ? I.on_plane_line(T[std::size_t(k)], T[std::size_t(l)])
                                          : I.line_key(Impl::kThroughV, {T[std::size_t(k)], T[std::size_t(l)], Vec3{}});
    h[std::size_t(k)] = I.add(std::move(L));
  }
  {  // T's plane, the side away from v
    Line L = I.plane_line(T[0], T[1], T[2], -ov);
    L.keys = {I.cut_key(T[0], os[0], T[1], os[1]), I.cut_key(T[1], os[1], T[2], os[2]), I.cut_key(T[2], os[2], T[0], os[0])};
    int on = -1;  // an edge of T in the receiver's plane (T is not coplanar: at most one)
    for (int k = 0; k < 3; ++k)
      if (os[k] == 0 && os[(k + 1) % 3] == 0) on = k;
    L.line_key = on >= 0 ? I.on_plane_line(T[std::size_t(on)], T[std::size_t((on + 1) % 3)]) : I.line_key(Impl::kTrianglePlane, {T[0], T[1], T[2]});
    h[3] = I.add(std::move(L));
  }
  std::vector<std::vector<int>> next;
  for (std::vector<int>& P : I.pieces) {
    std::vector<std::vector<int>> outs;
    std::vector<int> inside = P;
    bool meets = true;
    for (int hm : h) {
      std::vector<int> in, out;
      I.clip(inside, hm, in, out);
      if (!out.empty()) outs.push_back(std::move(out));
      inside.swap(in);
      if (inside.empty()) {
        meets = false;
        break;
      }
    }
    if (!meets) next.push_back(std::move(P));  // T's region meets P in no area: P stays whole
    else
      for (auto& o : outs) next.push_back(std::move(o));
    if (next.size() > max_pieces) return false;
  }
  I.pieces.swap(next);
  return true;
}

}  // namespace vkd
