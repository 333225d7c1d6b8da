// vtk_domains.h: writes vkd's domains as VTK XML files for ParaView. No VTK (and no CGAL) type
// appears here; VTK stays inside vtk_domains.cpp. Every file is written in double precision
// (Float64 points) to a temporary name and renamed, so it appears whole or not at all.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "vkd/domain.h"
#include "vkd/geometry.h"
#include "vkd/kernel.h"
#include "vkd/scene.h"

namespace vkd {

/// A labelled point of a query (x, the observer, an ancestor, a photon, a photon's ancestor).
struct LabelledPoint {
  std::string role;  ///< e.g. "x", "observer", "ancestor-0", "photon-0", "photon-0-ancestor"
  int role_code = 0; ///< 0 x, 1 observer, 2 ancestor, 3 photon, 4 photon ancestor
  Vec3 p{};
};

/// A domain as polygons, one VTK cell per DomainCell (split_cells() must have filled the cells;
/// throws std::logic_error otherwise). Cell data: `triangle_id` (the source triangle), `piece` (the
/// piece's index in the domain), `area` and `kernel_integral` (the cell's exact values, correctly
/// rounded); point data: `kernel` (K at the vertex, for the box of half-widths k centred at x).
/// Field data: `factor` and `area` (correctly rounded) and the same to 30 digits as strings.
void write_domain_vtp(const std::string& path, const Domain& d, const KernelBox& k, const Vec3& x);

/// The box B(x) as its six faces (quads), with point data `kernel` (zero at the corners) and
/// cell data `face` (0..5: -x, +x, -y, +y, -z, +z).
void write_box_vtp(const std::string& path, const KernelBox& k, const Vec3& x);

/// Points as vertices with point data `role` (string), `role_code`, `kernel` (K at the point) and
/// `label` (for display: the roles of all points at the same position, joined by " = ", on the
/// first of them; empty on the others).
void write_points_vtp(const std::string& path, const std::vector<LabelledPoint>& points, const KernelBox& k,
                      const Vec3& x);

/// The whole scene as triangles, with cell data `triangle_id`.
void write_scene_vtp(const std::string& path, const Scene& scene);

/// A multiblock (.vtm) naming VTK files by paths relative to the .vtm's folder: (name, file).
void write_multiblock_vtm(const std::string& path, const std::vector<std::pair<std::string, std::string>>& blocks);

}  // namespace vkd
