#pragma once
/// \file The field pipeline over a whole frame sequence (what `facet field` and `facet run`'s
/// field stage do): every frame through FieldPipeline, the decisions as CSV, the maps, and — when
/// the frames carry the simulator's ground truth — the canopy volume, height and decision errors.
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "facet/field/field_pipeline.hpp"
#include "facet/field/field_truth.hpp"

namespace facet::field {

struct FieldSequenceResult {
  std::size_t frames = 0;
  FieldMaps maps;
  std::array<std::size_t, 4> decisions{};  ///< per voxel::Steering value
  StageTimes total;                         ///< summed over the frames
  std::string decisions_csv;                ///< one line per frame (header first)
  bool truth = false;                       ///< every frame carried the simulator's ground truth
  std::size_t correct = 0;                  ///< decisions equal to the truth's (when truth)
  std::size_t unsafe_straight = 0;          ///< straight with a solid obstacle in the rectangle (when truth)
  std::optional<voxel::ColumnMaps> truth_maps;
  std::optional<HeightComparison> heights;
  /// PoseSource::kIcp: the mapped poses against the given ones (the simulator's truth), over the
  /// frames where both are usable, and the pairs ICP did not converge on (bridged).
  std::size_t icp_pairs = 0, icp_bridged = 0;
  double pose_rmse_m = 0, pose_max_m = 0;
};

/// One frame of a sequence: a decoded organized ToF frame, or four phase images that the
/// pipeline decodes (then `cloud` is the simulator's frame, read for its ground truth only, or
/// empty).
struct FieldFrame {
  PointCloud cloud;
  std::optional<sensor::TofPhaseImages> raw;
  CameraIntrinsics camera;  ///< of `raw`
};

/// Streams the frames `frame(0)` … `frame(poses.size() − 1)` (decoded organized ToF frames, one
/// in memory at a time) at `poses` (T_world_sensor, one per frame; NaN poses are frames the
/// pipeline reports as bad_pose). `progress(done, total)` may be empty.
FieldSequenceResult RunFieldSequence(const std::function<PointCloud(std::size_t)>& frame,
                                     const std::vector<Pose3>& poses, const FieldPipelineConfig& config,
                                     const std::function<void(std::size_t, std::size_t)>& progress = {});
/// The same over frames that may be raw phase images (FieldPipeline::ProcessRaw).
FieldSequenceResult RunFieldFrames(const std::function<FieldFrame(std::size_t)>& frame,
                                   const std::vector<Pose3>& poses, const FieldPipelineConfig& config,
                                   const std::function<void(std::size_t, std::size_t)>& progress = {});

/// {"frames","canopy_volume_m3","decisions":{left,right,straight,stop},"time_ms_per_frame",
///  "stage_ms_per_frame","maps_ms","voxel_m","voxels","morphology_skipped"} plus, with truth,
/// "canopy_volume_truth_m3","decision_accuracy","unsafe_straight","height_error_voxels"; "poses"
/// names the pose source, and with ICP "icp":{pairs,bridged} and "pose_error_m":{rmse,max}.
nlohmann::json FieldSequenceJson(const FieldSequenceResult& result, const FieldPipelineConfig& config);

}  // namespace facet::field
