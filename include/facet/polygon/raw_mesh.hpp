#pragma once
/// \file The raw mesh of an organized cloud (seed 001 §2.3: neighbouring points are connected
/// only when they are close, so that door ways and other depth jumps stay open). Each 2×2 block of
/// valid pixels gives two triangles split along its shorter diagonal (one when a corner is
/// missing); a triangle is made only when each of its edges is at most max_edge_m +
/// max_edge_relative × the range of the nearer endpoint (its distance to the sensor origin, or the
/// range given per point for sweeps whose sensor moves between rows).
#include "facet/core/mesh.hpp"
#include "facet/core/point_cloud.hpp"

#include <vector>

namespace facet::polygon {

struct RawMeshConfig {
  double max_edge_relative = 0.05;  ///< [-], >= 0: max edge length per metre of range
  double max_edge_m = 0.0;          ///< [m], >= 0: added to the range term
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const RawMeshConfig& config);

/// Vertices are the valid points (in index order), triangles counter-clockwise seen from the
/// sensor. An unorganized cloud gives a mesh without triangles.
TriangleMesh MeshOrganized(const PointCloud& cloud, const RawMeshConfig& config = {});
/// The same with each point's range given (range_m.size() == cloud.size(); e.g. a 2D laser swept
/// along a path, one row per scan, ranges from the laser at its own pose). Throws
/// std::invalid_argument on a size mismatch.
TriangleMesh MeshOrganized(const PointCloud& cloud, const std::vector<float>& range_m, const RawMeshConfig& config = {});

}  // namespace facet::polygon
