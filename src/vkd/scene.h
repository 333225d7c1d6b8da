// scene.h: a scene is a triangle soup in scene units; every triangle counts.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "vkd/geometry.h"

namespace vkd {

/// What loading found, for the user: nothing is dropped, these are only reported.
struct SceneStats {
  std::size_t faces = 0;                  ///< polygon faces read (before fan triangulation)
  std::size_t recovered_nonmanifold = 0;  ///< faces OpenMesh refused and vkd re-added with duplicated vertices
  std::size_t degenerate = 0;             ///< triangles with zero area (exactly)
  std::size_t duplicated = 0;             ///< triangles with the same vertex set as an earlier one
};

/// Triangles in input order: polygon faces are fan-triangulated from their first vertex, so a
/// triangle's index is its position in this order (0-based).
struct Scene {
  std::vector<Triangle> triangles;
  std::vector<std::string> groups;  ///< OBJ only: each triangle's group (`g`, else `usemtl`) name; else empty
  SceneStats stats;
  std::vector<std::string> warnings;
};

/// Loads OBJ, OFF, PLY or STL (by extension). Throws InputError "FILE[:LINE]: ..." on bad input:
/// malformed numbers, NaN or infinite coordinates, zero or out-of-range face indices, faces with
/// fewer than three vertices, an empty mesh.
Scene load_mesh(const std::string& path);

/// The most triangles a scene may have (VKD_MAX_TRIANGLES, default kDefaultMaxTriangles): readers
/// stream their input and refuse, naming this limit, as soon as a scene would exceed it.
constexpr std::size_t kDefaultMaxTriangles = 20000000;
std::size_t max_scene_triangles();

/// Fills stats.degenerate / stats.duplicated and the warnings (exact tests).
void analyze_scene(Scene& scene, const std::string& what);

}  // namespace vkd
