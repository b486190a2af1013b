#pragma once
/// \file What the simulator's ground truth says about a field frame: the per-point extra field
/// "class" (3 = vegetation; 0 = outlier or mixed pixel, no surface) marks the plant returns.
/// Truth of the canopy: the voxels holding plant returns (noise of a few millimetres moves few
/// points across 5 cm voxels); truth of the steering: the plant returns within the obstacle gate
/// that lie inside the rectangle, split by side (y > 0 left) instead of by k-means.
#include <Eigen/Core>
#include <vector>

#include "facet/field/field_pipeline.hpp"

namespace facet::field {

/// Plant returns inside the rectangle from which the truth calls it a solid obstacle (the safety
/// count "straight although an obstacle is inside"): fewer are a leaf tip grazing the edge, which
/// the filters may rightly remove (a 204×204 pixel at 1 m is 3.4 mm wide).
inline constexpr std::size_t kSolidObstaclePixels = 5;

/// True when the cloud carries the simulator's "class" field.
bool HasSimulatorTruth(const PointCloud& frame);

struct FrameTruth {
  std::vector<Eigen::Vector3f> plant_points_world;  ///< [m] valid returns of class 3
  voxel::Steering steering = voxel::Steering::kStraight;
  std::size_t plant_points_in_rectangle = 0;
};

/// `frame` is the unfiltered frame as simulated; empty truth without the class field or with an
/// unusable pose.
FrameTruth TruthOfFrame(const PointCloud& frame, const Pose3& T_world_sensor,
                        const FieldPipelineConfig& config);

/// The true canopy: the voxels of the plant returns of every frame (min_points_per_voxel), with
/// the map's own morphology (canopy volume is defined on the closed voxel set, for the truth as
/// for the measurement), as plant columns.
voxel::ColumnMaps TruthCanopy(const voxel::VoxelGrid& plant_grid, const FieldPipelineConfig& config);

/// Height-map agreement of two column maps over the columns where both have a plant top.
struct HeightComparison {
  std::size_t columns = 0;           ///< compared columns
  double mean_abs_error_voxels = 0;  ///< mean |top_measured − top_truth| [voxels]
  double p90_abs_error_voxels = 0;   ///< 90th percentile [voxels]
  double missed_fraction = 0;        ///< truth columns with a plant where the measurement has none
};
HeightComparison CompareHeights(const voxel::ColumnMaps& measured, const voxel::ColumnMaps& truth);

}  // namespace facet::field
