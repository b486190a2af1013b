#pragma once
/// \file A triangle mesh: vertices with optional per-vertex fields (a PointCloud), triangles as
/// vertex indices, optional per-triangle colour and label (plane id).
#include <array>
#include <cstdint>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet {

struct TriangleMesh {
  PointCloud vertices;                                  ///< unorganized; every vertex valid
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
  std::vector<std::uint32_t> triangle_rgba;             ///< empty or one per triangle, 0xAARRGGBB
  std::vector<std::uint32_t> triangle_labels;           ///< empty or one per triangle (plane id)

  /// Throws std::invalid_argument when an index is out of range or a per-triangle field has the
  /// wrong size.
  void CheckConsistent() const;
};

}  // namespace facet
