// The per-frame field pipeline: decode → filter → register → voxel update → obstacle decision.
#include "facet/field/field_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace facet::field {
namespace {
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point from) {
  return std::chrono::duration<double, std::milli>(Clock::now() - from).count();
}

bool SameCamera(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx &&
         a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2 && a.k3 == b.k3 && a.p1 == b.p1 && a.p2 == b.p2;
}

FrameReport Stop(FrameStatus status, FrameReport report) {
  report.status = status;
  report.decision.steering = voxel::Steering::kStop;  // in doubt, the robot stops
  return report;
}
}  // namespace

filter::FilterStageConfig ObstacleFilterDefaults() {
  filter::FilterStageConfig c;
  c.range_gate = true;
  c.depth_edges = false;
  c.median_config.min_support = 2;
  return c;
}

registration::IcpConfig FieldIcpDefaults() {
  registration::IcpConfig c;
  c.metric = registration::IcpMetric::kPointToPlane;
  c.source_voxel_m = 0.02;
  c.max_correspondence_m = 0.3;
  c.min_correspondence_m = 0.02;
  c.max_iterations = 30;
  return c;
}

const char* ToString(PoseSource s) {
  switch (s) {
    case PoseSource::kGiven:
      return "given";
    case PoseSource::kIcp:
      return "icp";
  }
  return "unknown";
}

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  decode_ms += o.decode_ms, filter_ms += o.filter_ms, register_ms += o.register_ms;
  voxel_ms += o.voxel_ms, obstacle_ms += o.obstacle_ms;
  return *this;
}

const char* ToString(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kBadPose:
      return "bad_pose";
    case FrameStatus::kEmptyFrame:
      return "empty_frame";
    case FrameStatus::kDecodeFailed:
      return "decode_failed";
  }
  return "unknown";
}

void Validate(const FieldPipelineConfig& c) {
  sensor::Validate(c.decode);
  filter::Validate(c.filter);
  filter::Validate(c.obstacle_filter);
  voxel::Validate(c.grid);
  voxel::Validate(c.obstacle);
  voxel::Validate(c.kernel);
  voxel::Validate(c.columns);
  registration::Validate(c.icp);
  if (c.min_points_per_voxel < 1)
    throw std::invalid_argument("FieldPipelineConfig.min_points_per_voxel = 0 must be >= 1");
}

Pose3 LevelFrame(const Pose3& T_world_sensor) {
  const Eigen::Matrix3d R = T_world_sensor.rotation.toRotationMatrix();
  Eigen::Vector3d forward(R(0, 2), R(1, 2), 0.0);                                 // camera z, levelled
  if (forward.norm() < 1e-6) forward = Eigen::Vector3d(-R(0, 1), -R(1, 1), 0.0);  // looking down: camera −y
  forward.normalize();
  Eigen::Matrix3d level;
  level.col(0) = forward;
  level.col(1) = Eigen::Vector3d::UnitZ().cross(forward);
  level.col(2) = Eigen::Vector3d::UnitZ();
  return Pose3(Eigen::Quaterniond(level), T_world_sensor.translation);
}

FieldPipeline::FieldPipeline(const FieldPipelineConfig& config) : config_(config), grid_(config.grid) {
  Validate(config_);
}

FrameReport FieldPipeline::ProcessRaw(const sensor::TofPhaseImages& raw, const CameraIntrinsics& camera,
                                      const Pose3& T_world_sensor) {
  const auto start = Clock::now();
  const sensor::TofDecodeResult decoded = sensor::DecodeTof(raw, config_.decode);
  FrameReport report;
  if (decoded.status == sensor::TofStatus::kSizeMismatch || decoded.width != camera.width ||
      decoded.height != camera.height) {
    report.times.decode_ms = Ms(start);
    return Stop(FrameStatus::kDecodeFailed, report);
  }
  if (rays_.empty() || !SameCamera(camera, rays_camera_)) {
    rays_ = sensor::UnitPixelRays(camera);
    rays_camera_ = camera;
  }
  PointCloud cloud = sensor::TofToCloud(decoded.distance_m, decoded.amplitude, camera, rays_);
  const double decode_ms = Ms(start);
  report = Process(cloud, T_world_sensor);
  report.times.decode_ms = decode_ms;
  return report;
}

FrameReport FieldPipeline::Process(PointCloud& frame, const Pose3& T_world_sensor) {
  FrameReport report;
  auto t = Clock::now();
  // Both branches filter the frame's range image (computed once): the obstacle branch its own copy.
  // The images are members: their memory is reused from frame to frame.
  std::vector<float>& range = range_;
  std::vector<float>& near = near_;
  std::vector<float>& map = map_;
  filter::RangeImage(frame, range);
  near = range;
  map = range;
  const filter::FilterStageResult near_result =
      filter::FilterRangeImage(frame, near, config_.obstacle_filter, scratch_);
  report.filter = filter::FilterRangeImage(frame, map, config_.filter, scratch_);
  if (report.filter.input_valid == 0) return Stop(FrameStatus::kEmptyFrame, report);
  // The obstacle branch's points at their filtered ranges, then the map branch moves the frame.
  std::vector<Eigen::Vector3f> near_points;
  near_points.reserve(near_result.output_valid);
  for (std::size_t i = 0; i < near.size(); ++i)
    if (!std::isnan(near[i])) near_points.push_back(frame.points[i] * (near[i] / range[i]));
  filter::MoveToRanges(frame, range, map);
  report.times.filter_ms = Ms(t);

  t = Clock::now();
  const Pose3 pose = config_.poses == PoseSource::kIcp ? RegisterIcp(frame, T_world_sensor, report) : T_world_sensor;
  report.T_world_sensor = pose;
  if (!voxel::IsUsablePose(pose)) return Stop(FrameStatus::kBadPose, report);
  // The obstacle branch's points in the level robot frame.
  const Pose3 T_level_sensor = LevelFrame(pose).Inverse() * pose;
  const Eigen::Matrix3f R = T_level_sensor.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f tr = T_level_sensor.translation.cast<float>();
  for (Eigen::Vector3f& p : near_points) p = R * p + tr;
  report.times.register_ms = Ms(t);

  t = Clock::now();
  report.insert = grid_.Insert(frame, pose);
  report.times.voxel_ms = Ms(t);

  t = Clock::now();
  report.decision = voxel::DecideSteering(near_points, config_.obstacle);
  report.times.obstacle_ms = Ms(t);
  if (report.filter.output_valid == 0) return Stop(FrameStatus::kEmptyFrame, report);
  return report;
}

Pose3 FieldPipeline::RegisterIcp(const PointCloud& frame, const Pose3& given, FrameReport& report) {
  if (!odometry_) {  // the first frame with a usable pose anchors the chain
    if (voxel::IsUsablePose(given)) odometry_ = Odometry{frame, given, Pose3()};
    return given;
  }
  const registration::IcpResult r =
      registration::AlignIcp(frame, odometry_->previous, odometry_->motion, config_.icp);
  report.icp = r.status;
  // A pair that did not converge (too few points, a degenerate view) is bridged by the last
  // motion rather than by its own pose, whose free direction is arbitrary.
  if (r.converged) odometry_->motion = r.T_target_source;
  odometry_->T_world_previous = odometry_->T_world_previous * odometry_->motion;
  odometry_->previous = frame;
  return odometry_->T_world_previous;
}

std::vector<voxel::VoxelKey> ApplyMapMorphology(const std::vector<voxel::VoxelKey>& keys,
                                                const FieldPipelineConfig& config, bool* skipped) {
  if (skipped != nullptr) *skipped = false;
  if (keys.empty() || (!config.open && !config.close)) return keys;
  voxel::BitGrid bits;
  try {
    bits = voxel::BitGrid::FromKeys(keys, 2 * config.kernel.radius);
  } catch (const std::invalid_argument&) {  // the map's box is too large for a dense pass
    if (skipped != nullptr) *skipped = true;
    return keys;
  }
  if (config.open) bits = voxel::Open(bits, config.kernel);
  if (config.close) bits = voxel::Close(bits, config.kernel);
  return bits.Keys();
}

FieldMaps FieldPipeline::Maps() const {
  FieldMaps maps;
  auto t = Clock::now();
  const std::vector<voxel::VoxelKey> occupied = grid_.Occupied(config_.min_points_per_voxel);
  maps.mapped_voxels = occupied.size();
  const std::vector<voxel::VoxelKey> morphed =
      ApplyMapMorphology(occupied, config_, &maps.morphology_skipped);
  maps.morphed_voxels = morphed.size();
  maps.morphology_ms = Ms(t);
  t = Clock::now();
  maps.columns = voxel::ComputeColumnMaps(morphed, grid_.voxel_size_m(), config_.columns);
  maps.columns_ms = Ms(t);
  return maps;
}

}  // namespace facet::field
