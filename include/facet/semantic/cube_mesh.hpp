#pragma once
/// \file Seed 003 §4 (fig. 4): the refined, axis-aligned model meshed on an octree of cubes.
///
/// The octree is used at its leaf level only: the cubes of edge `cube_m` on the grid of integer
/// multiples of cube_m (kept as a hash set of cube keys; a tree above the leaves adds nothing to
/// the mesh). Per plane, the points within `max_distance_m` of it are projected along the world
/// axis closest to its normal (the dominant axis a; the other two axes b, c span the cells); the
/// cells of the b–c grid covered by the concave outline of those points (polygon::OutlinePointSet,
/// which bridges the gaps between scan lines but keeps holes and notches such as windows and door
/// gaps) become quads whose four corners are lifted along a onto the refined plane. So every vertex
/// lies on its plane, quads of one plane share their corners (one connected sheet per part), and the
/// sheet is stepped in cubes along the outline: a wall's mesh area is its outline's area ± about
/// half a cube along its perimeter. Each occupied quad marks the cube containing its centre.
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/semantic/refine.hpp"
#include "facet/semantic/scene.hpp"

namespace facet::semantic {

struct CubeMeshConfig {
  double cube_m = 0.05;              ///< [m], > 0: edge of the octree's leaf cubes (seed 003: 5 cm)
  double max_distance_m = 0.1;       ///< [m], > 0: points farther from their plane are not meshed
  std::size_t max_cells = 4'000'000; ///< [cells], >= 1: a plane whose outline box needs more is skipped
  bool include_wildcard = true;      ///< mesh the wildcard (nofeature) planes too (not refined)
};
/// Throws std::invalid_argument naming the field.
void Validate(const CubeMeshConfig& config);

enum class CubeMeshStatus : std::uint8_t {
  kOk,
  kEmpty,     ///< no plane gave a cell
  kTooLarge,  ///< some plane's outline needed more than max_cells cells (that plane skipped)
};
/// "ok", "empty", "too_large".
std::string ToString(CubeMeshStatus s);

struct CubeMeshResult {
  CubeMeshStatus status = CubeMeshStatus::kOk;
  TriangleMesh mesh;        ///< triangle_labels = model plane index + 1; no colours
  std::size_t cubes = 0;    ///< distinct occupied leaf cubes
  std::size_t quads = 0;    ///< one per occupied plane cell (two triangles)
};

/// `points[k]` are the points of `planes[k]` (same frame). std::invalid_argument when the sizes
/// differ or the config is out of range.
CubeMeshResult BuildCubeMesh(const std::vector<ModelPlane>& planes,
                             const std::vector<std::vector<Eigen::Vector3d>>& points, std::size_t wildcard_id,
                             const CubeMeshConfig& config = {});

/// The points of each model plane (the union of its members' points in `scene`), rotated by
/// `rotation` about the origin (the frame of Rotate(planes, rotation)).
std::vector<std::vector<Eigen::Vector3d>> ModelPlanePoints(const ObservedScene& scene,
                                                           const std::vector<ModelPlane>& planes,
                                                           const Eigen::Matrix3d& rotation);

/// Area of the triangles whose label is `plane_label` (0: all) [m²].
double MeshArea(const TriangleMesh& mesh, std::uint32_t plane_label = 0);

}  // namespace facet::semantic
