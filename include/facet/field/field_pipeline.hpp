#pragma once
/// \file The streaming per-frame pipeline of the field robot (seed 004 fig. 3): decode → filter →
/// register → voxel update → obstacle decision, with the time of each stage. The voxel space is
/// the only state kept between frames; Maps() turns it into the canopy products.
///
/// Register: the pose of each frame comes from outside (the simulator's poses.txt or an
/// odometry), or from the registration module's ICP (frame to frame, chained: the given pose
/// anchors the first frame only); the stage transforms the close-range points into the robot's
/// level frame (x along the camera's heading, z up, origin at the camera) for the obstacle
/// decision.
#include <cstdint>
#include <optional>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/filter/filter_stage.hpp"
#include "facet/registration/icp.hpp"
#include "facet/sensor/tof.hpp"
#include "facet/voxel/columns.hpp"
#include "facet/voxel/morphology.hpp"
#include "facet/voxel/obstacle.hpp"
#include "facet/voxel/voxel_grid.hpp"

namespace facet::field {

/// The obstacle branch's filter defaults (see FieldPipelineConfig::obstacle_filter).
filter::FilterStageConfig ObstacleFilterDefaults();

/// Where the register stage gets each frame's pose.
enum class PoseSource : std::uint8_t {
  kGiven,  ///< the pose passed with the frame (simulator, external odometry)
  kIcp,    ///< frame-to-frame ICP of the filtered frames, chained from the first given pose
};
const char* ToString(PoseSource source);

/// The ICP defaults of the field stage: point to plane on 2 cm voxels of the filtered frames
/// (a 204×204 frame keeps ~10 k points), correspondences within 0.3 m (a frame is ~10 cm of
/// travel from the last).
registration::IcpConfig FieldIcpDefaults();

struct FieldPipelineConfig {
  sensor::TofDecodeConfig decode;
  filter::FilterStageConfig filter;  ///< the map branch (no range gate)
  /// The obstacle branch, on its own copy of the decoded frame: the background gate (< 1 m),
  /// amplitude and a median that keeps 2-pixel leaf tips (min_support 2); no depth-edge removal,
  /// which would eat the thin plant parts that reach into the robot's path (recall over
  /// precision: a mixed pixel costs a needless stop, a lost leaf a collision).
  filter::FilterStageConfig obstacle_filter = ObstacleFilterDefaults();
  voxel::VoxelGridConfig grid;
  voxel::ObstacleConfig obstacle;
  std::uint32_t min_points_per_voxel = 1;  ///< [-], >= 1: sparser voxels are not mapped
  bool close = true;                       ///< morphological closing of the map (fills gaps)
  bool open = false;                       ///< morphological opening before it (removes specks)
  voxel::KernelConfig kernel;              ///< of the opening and closing
  voxel::ColumnMapConfig columns;
  PoseSource poses = PoseSource::kGiven;
  /// kIcp: a pair that does not converge is bridged by the last motion (as `facet odometry`).
  registration::IcpConfig icp = FieldIcpDefaults();
};
void Validate(const FieldPipelineConfig& config);

/// [ms] per stage of one frame.
struct StageTimes {
  double decode_ms = 0, filter_ms = 0, register_ms = 0, voxel_ms = 0, obstacle_ms = 0;
  double Total() const { return decode_ms + filter_ms + register_ms + voxel_ms + obstacle_ms; }
  StageTimes& operator+=(const StageTimes& o);
};

enum class FrameStatus : std::uint8_t { kOk, kBadPose, kEmptyFrame, kDecodeFailed };
const char* ToString(FrameStatus status);

struct FrameReport {
  FrameStatus status = FrameStatus::kOk;
  voxel::ObstacleDecision decision;  ///< steering kStop whenever status != kOk
  filter::FilterStageResult filter;
  voxel::InsertResult insert;
  StageTimes times;
  Pose3 T_world_sensor;  ///< the pose the frame was mapped with (given, or ICP's)
  /// kIcp from the second frame on: the pair's status (a pair that did not converge is bridged).
  std::optional<registration::IcpStatus> icp;
};

/// The robot's level frame at a camera pose: origin at the camera, x = the camera's optical axis
/// projected on the horizontal plane (world z up), z up. Falls back to the camera's −y when the
/// camera looks straight down.
Pose3 LevelFrame(const Pose3& T_world_sensor);

struct FieldMaps {
  voxel::ColumnMaps columns;
  std::size_t mapped_voxels = 0;    ///< occupied voxels before morphology
  std::size_t morphed_voxels = 0;   ///< after it
  bool morphology_skipped = false;  ///< the map's box was too large for the dense morphology
  double morphology_ms = 0, columns_ms = 0;
};

/// The map's morphology of `config` (opening, then closing, with config.kernel) on voxel keys.
/// When the keys' bounding box exceeds BitGrid::kMaxVoxels (a stray point kilometres away) the
/// keys are returned unchanged and *skipped (if given) is set.
std::vector<voxel::VoxelKey> ApplyMapMorphology(const std::vector<voxel::VoxelKey>& keys,
                                                const FieldPipelineConfig& config, bool* skipped = nullptr);

class FieldPipeline {
 public:
  explicit FieldPipeline(const FieldPipelineConfig& config = {});

  /// A decoded organized ToF frame (sensor frame, intensity = amplitude) at T_world_sensor.
  /// The cloud is filtered in place.
  FrameReport Process(PointCloud& frame, const Pose3& T_world_sensor);
  /// Four phase images: decoded (eq. 1–4) and back-projected with `camera`, then Process.
  FrameReport ProcessRaw(const sensor::TofPhaseImages& raw, const CameraIntrinsics& camera,
                         const Pose3& T_world_sensor);

  const voxel::VoxelGrid& grid() const { return grid_; }
  /// Morphology and column maps of the voxel space so far.
  FieldMaps Maps() const;

 private:
  Pose3 RegisterIcp(const PointCloud& frame, const Pose3& given, FrameReport& report);

  FieldPipelineConfig config_;
  voxel::VoxelGrid grid_;
  CameraIntrinsics rays_camera_;       // the camera of rays_ (ProcessRaw)
  std::vector<Eigen::Vector3f> rays_;  // its unit pixel rays, computed on its first frame
  std::vector<float> range_, near_, map_, scratch_;  // Process's range images (memory reused)
  struct Odometry {                    // PoseSource::kIcp, once anchored
    PointCloud previous;               // the last registered filtered frame
    Pose3 T_world_previous;
    Pose3 motion;                      // T_previous_current of the last pair
  };
  std::optional<Odometry> odometry_;
};

}  // namespace facet::field
