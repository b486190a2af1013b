#pragma once
/// \file The compact model: the triangulated polygons (or quadtree surfaces) of every plane as one
/// mesh with per-triangle plane id and colour, and its statistics.
///
/// Compression rate (seed 000 table III): the paper does not spell the formula out; the one that
/// reproduces both of its rows on 176×144 = 25,344-point frames is
///   compression = 1 − 3·T / N
/// with T the model's triangles (each stored as three points) and N the input points: 55 triangles
/// → 0.99 and 184 triangles → 0.98 (1 − T/N would give 1.00 and 0.99). N counts the valid points.
#include <cstdint>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/polygon/outline.hpp"
#include "facet/polygon/quadtree.hpp"

namespace facet::polygon {

enum class SurfaceKind : std::uint8_t {
  kPolygons,  ///< ear-clipped polygons with holes (triangulate.hpp)
  kQuadtree,  ///< quadtree surfaces (quadtree.hpp)
};

struct ModelMeshConfig {
  SurfaceKind surface = SurfaceKind::kPolygons;
  QuadtreeConfig quadtree;  ///< used with kQuadtree
  /// [threads], >= 0: threads triangulating the polygons (one task each): 1 (default): serial on
  /// the calling thread; 0: oneTBB's default (the caller's current task arena); N > 1: N threads
  /// (as OutlineConfig::threads). The mesh is bit-identical for every value.
  int threads = 1;
};

/// A distinct, deterministic colour per plane id (0xAARRGGBB, opaque; id 0 grey).
std::uint32_t PlaneColor(std::uint32_t plane_id);

/// One mesh of all polygons: vertices on their planes, triangles counter-clockwise seen from the
/// plane normal, triangle_labels = plane id, triangle_rgba = PlaneColor(plane id). Polygons whose
/// triangulation fails (never for valid polygons) contribute the triangles found. Throws
/// std::invalid_argument when config.threads < 0.
TriangleMesh BuildModelMesh(const std::vector<PlanarPolygon>& polygons, const ModelMeshConfig& config = {});

struct ModelStatistics {
  std::size_t regions = 0;          ///< distinct plane ids with at least one polygon
  std::size_t polygons = 0;
  std::size_t vertices = 0;         ///< polygon vertices (all rings)
  std::size_t triangles = 0;        ///< triangles of the mesh
  std::size_t input_points = 0;     ///< N: valid points of the cloud
  std::size_t modelled_points = 0;  ///< valid points whose plane has triangles (the distances below)
  double compression_rate = 0.0;    ///< 1 − 3·triangles / N (see the file comment)
  double mean_distance_m = 0.0;     ///< [m] mean distance of a modelled point to its plane's triangles
  double rms_distance_m = 0.0;      ///< [m]
  double max_distance_m = 0.0;      ///< [m]
};

/// Statistics of `mesh` (from BuildModelMesh(polygons)) against the labelled cloud.
ModelStatistics ComputeModelStatistics(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                                       const std::vector<PlanarPolygon>& polygons, const TriangleMesh& mesh);

/// Euclidean distance from p to the triangle abc [m].
double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

/// Distance of each point to the nearest triangle of `mesh` [m] (infinity for an empty mesh).
/// Triangles are bucketed in a uniform grid; exact.
std::vector<double> DistancesToMesh(const std::vector<Eigen::Vector3d>& points, const TriangleMesh& mesh);

}  // namespace facet::polygon
