// Splitting pieces into convex cells: a constrained Delaunay triangulation on CGAL's exact kernel,
// faces inside the piece found by their nesting level (odd: inside the outer ring, outside the
// holes). No epsilon: every predicate and construction is exact, and every cell's integral is the
// exact closed form. A self-check (the cells of a piece must sum exactly to the piece) fails loudly.
#include "vkd/exact_cells.h"

#include "vkd/cgal_kernel.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <list>
#include <stdexcept>

#include "vkd/exact_piece.h"

namespace vkd {

namespace {

using Q = mpq_class;
using Q3 = std::array<Q, 3>;
using QP2 = Pt2<Q>;
using QRing = std::vector<QP2>;
using EK = cgal::ExactKernel;

struct FaceInfo {
  int nesting_level = -1;
  bool inside() const { return nesting_level % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_2<EK>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, EK>;
using Fb = CGAL::Constrained_triangulation_face_base_2<EK, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<EK, Tds, CGAL::Exact_intersections_tag>;
using Face = CDT::Face_handle;

// Flood fill from `start` across unconstrained edges; constrained edges met are queued in `border`.
void mark(CDT& cdt, Face start, int level, std::list<CDT::Edge>& border) {
  if (start->info().nesting_level != -1) return;
  std::list<Face> queue{start};
  while (!queue.empty()) {
    Face f = queue.front();
    queue.pop_front();
    if (f->info().nesting_level != -1) continue;
    f->info().nesting_level = level;
    for (int i = 0; i < 3; ++i) {
      Face n = f->neighbor(i);
      if (n->info().nesting_level != -1) continue;
      if (cdt.is_constrained(CDT::Edge(f, i)))
        border.push_back(CDT::Edge(f, i));
      else
        queue.push_back(n);
    }
  }
}

// Nesting levels: 0 for the unbounded region, +1 across each constrained edge.
void mark_domains(CDT& cdt) {
  std::list<CDT::Edge> border;
  mark(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    CDT::Edge e = border.front();
    border.pop_front();
    Face n = e.first->neighbor(e.second);
    if (n->info().nesting_level == -1) mark(cdt, n, e.first->info().nesting_level + 1, border);
  }
}

bool convex_ccw(const QRing& r) {
  const std::size_t n = r.size();
  for (std::size_t i = 0; i < n; ++i)
    if (cross2(r[(i + n - 1) % n], r[i], r[(i + 1) % n]) < 0) return false;
  return true;
}

Q exact_q(const EK::FT& v) { return Q(CGAL::exact(v)); }

std::vector<Vec3> lift_ring(const PlaneFrame<Q>& f, const QRing& r) {
  std::vector<Vec3> out;
  for (const auto& p : r) {
    Q3 P = f.lift(p);
    out.push_back({round_to_double(P[0]), round_to_double(P[1]), round_to_double(P[2])});  // as the pieces' rings (exact_receivers.cpp, integrate)
  }
  return out;
}

void split_piece(DomainPiece& piece, const Q3& x, const Q3& invh) {
  const ExactPieceGeometry& g = *piece.exact;
  piece.cells.clear();
  const std::vector<QRing>& rings = g.exact_rings();
  if (rings.size() == 1 && convex_ccw(rings[0])) {
    piece.cells.push_back({piece.rings[0], piece.area, piece.kernel_integral});
    return;
  }
  CDT cdt;
  for (const auto& r : rings) {
    std::vector<EK::Point_2> pts;
    for (const auto& p : r) pts.emplace_back(EK::FT(p[0]), EK::FT(p[1]));
    cdt.insert_constraint(pts.begin(), pts.end(), true);
  }
  mark_domains(cdt);
  SqrtSum area, kern;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->info().inside()) continue;
    QRing tri;
    for (int i = 0; i < 3; ++i) tri.push_back({exact_q(f->vertex(i)->point().x()), exact_q(f->vertex(i)->point().y())});
    DomainCell c;
    c.ring = lift_ring(g.frame(), tri);
    integrate_rings(g.frame(), {tri}, x, invh, c.kernel_integral, c.area);
    area.add(c.area);
    kern.add(c.kernel_integral);
    piece.cells.push_back(std::move(c));
  }
  if (area != piece.area || kern != piece.kernel_integral)
    throw std::logic_error("split_cells: the triangulation of a piece of triangle " + std::to_string(piece.triangle) +
                           " does not sum exactly to the piece");
}

}  // namespace

void split_cells(Domain& d, const KernelBox& k, const Vec3& xd) {
  Q3 x, invh;
  for (int m = 0; m < 3; ++m) {
    x[m] = Q(xd[m]);
    invh[m] = 1 / Q(k.h[m]);
  }
  for (auto& p : d.pieces) {
    if (!p.exact) throw std::logic_error("split_cells: piece without exact geometry");
    split_piece(p, x, invh);
  }
}

}  // namespace vkd
