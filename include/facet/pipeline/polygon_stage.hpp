#pragma once
/// \file The polygon stage shared by `facet model` and `facet run`: optional merging of coplanar
/// regions, outlines, the triangulated model mesh and its statistics.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "facet/core/mesh.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/polygon/merge.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/outline.hpp"
#include "facet/polygon/reduction.hpp"
#include "facet/segmentation/segmentation_result.hpp"

namespace facet::pipeline {

struct PolygonStageConfig {
  bool enabled = true;               ///< `facet run`: outlines, triangles and the model mesh
  polygon::OutlineConfig outline;    ///< concave outlines with holes by default
  polygon::ModelMeshConfig mesh;     ///< triangulated polygons by default
  bool merge = false;                ///< merge neighbouring coplanar regions first (organized input only)
  polygon::MergeConfig merge_config;
};

struct PolygonStageResult {
  std::vector<std::uint32_t> labels;  ///< the segmentation's labels, after merging
  std::vector<Plane> planes;          ///< plane k (1-based label) is planes[k-1], after merging
  std::size_t merges = 0;
  polygon::OutlineResult outlines;
  std::vector<polygon::PlanarPolygon> polygons;
  TriangleMesh mesh;
  polygon::ModelStatistics statistics;
  /// Seed 001's reduction of the raw mesh (MeshOrganized at its defaults) by the model; no raw
  /// triangles (and no reduction) for an unorganized cloud.
  polygon::MeshReduction reduction;
  double time_ms = 0.0;  ///< merging, outlines, triangulation (statistics and reduction excluded)
};

/// Polygons and the model mesh of `segmentation` on `cloud`.
PolygonStageResult BuildPolygonModel(const PointCloud& cloud, const SegmentationResult& segmentation,
                                     const PolygonStageConfig& config);

/// {"polygons","vertices","triangles","regions","merges","input_points","modelled_points",
///  "compression_rate","rms_error_m","mean_error_m","max_error_m","region_status","grid_fallbacks",
///  "raw_triangles","unapproximated_triangles","reduction"} (ReductionJson; reduction null without
///  raw triangles).
nlohmann::json ModelJson(const PolygonStageResult& result);

/// {"raw_triangles","unapproximated_triangles","reduction"} of seed 001's reduction (null when
/// there are no raw triangles).
nlohmann::json ReductionJson(const polygon::MeshReduction& reduction);

/// One line of seed 001's reduction for a person ("raw mesh N triangles, M not in a modelled
/// plane: reduction R ..."), without a newline; empty when there is no reduction.
std::string ReductionSummary(const polygon::MeshReduction& reduction);
nlohmann::json ModelJson(const PolygonStageResult& result);

}  // namespace facet::pipeline
