#include "facet/sensor/simulate.hpp"

#include <cmath>
#include <random>

#include "facet/sensor/odometry.hpp"
#include "measure_grid.hpp"

namespace facet::sensor {

std::uint64_t FrameSeed(std::uint64_t seed, std::uint64_t frame_index) {
  // SplitMix64 of seed + golden-ratio multiples: well-spread, distinct seeds per frame.
  std::uint64_t z = seed + (frame_index + 1) * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

PointCloud SimulateRangeCamera(const RayCaster& caster, const RangeCameraConfig& config,
                               const Pose3& T_world_sensor, std::uint64_t seed) {
  Validate(config);
  const CameraIntrinsics intrinsics = IntrinsicsOf(config);
  detail::GridSpec spec;
  spec.width = intrinsics.width;
  spec.height = intrinsics.height;
  spec.along_z = config.depth == DepthKind::kAlongZ;
  spec.min_value_m = config.min_range_m;
  spec.max_value_m = config.max_range_m;
  spec.amplitude = config.amplitude;
  spec.true_normals = config.true_normals;
  spec.directions.reserve(static_cast<std::size_t>(spec.width) * spec.height);
  for (std::uint32_t v = 0; v < spec.height; ++v)
    for (std::uint32_t u = 0; u < spec.width; ++u)
      spec.directions.push_back(intrinsics.RayThroughPixel(u, v).normalized().cast<float>());
  std::mt19937_64 rng(seed);
  PointCloud cloud = detail::MeasureGrid(caster, spec, config.noise, T_world_sensor, rng);
  cloud.intrinsics = intrinsics;
  return cloud;
}

namespace {

detail::GridSpec LaserSpec(const Laser2DConfig& scan, std::uint32_t rows, const std::vector<double>& tilts) {
  detail::GridSpec spec;
  spec.width = BeamCount(scan);
  spec.height = rows;
  spec.min_value_m = scan.min_range_m;
  spec.max_value_m = scan.max_range_m;
  spec.true_normals = scan.true_normals;
  const double first = FirstBearingRad(scan), step = BearingIncrementRad(scan);
  spec.directions.reserve(static_cast<std::size_t>(spec.width) * rows);
  for (std::uint32_t v = 0; v < rows; ++v) {
    const double ct = std::cos(tilts[v]), st = std::sin(tilts[v]);
    for (std::uint32_t u = 0; u < spec.width; ++u) {
      const double b = first + step * u;
      // The scan plane pitched about the sensor y axis: elevation of the forward beam = tilt.
      spec.directions.push_back(
          Eigen::Vector3d(std::cos(b) * ct, std::sin(b), std::cos(b) * st).cast<float>());
    }
  }
  return spec;
}

}  // namespace

Laser2DFrame SimulateLaser2D(const RayCaster& caster, const Laser2DConfig& config,
                             const Pose3& T_world_sensor, std::uint64_t seed) {
  Validate(config);
  const detail::GridSpec spec = LaserSpec(config, 1, {0.0});
  std::mt19937_64 rng(seed);
  Laser2DFrame frame;
  frame.cloud = detail::MeasureGrid(caster, spec, config.noise, T_world_sensor, rng);
  LaserScan2D& scan = frame.scan;
  scan.angle_min_rad = FirstBearingRad(config);
  scan.angle_increment_rad = BearingIncrementRad(config);
  scan.max_range_m = config.max_range_m;
  scan.ranges_m.resize(spec.width);
  for (std::size_t i = 0; i < spec.width; ++i)
    scan.ranges_m[i] =
        frame.cloud.IsValid(i) ? frame.cloud.points[i].norm() : static_cast<float>(config.max_range_m);
  scan.robot_pose = PlanarPose(T_world_sensor);
  scan.odometry_pose = scan.robot_pose;
  return frame;
}

PointCloud SimulateLaser3D(const RayCaster& caster, const Laser3DConfig& config, const Pose3& T_world_sensor,
                           std::uint64_t seed) {
  Validate(config);
  const std::uint32_t rows = TiltRows(config);
  std::vector<double> tilts(rows);
  for (std::uint32_t v = 0; v < rows; ++v) tilts[v] = TiltRad(config, v);
  const detail::GridSpec spec = LaserSpec(config.scan, rows, tilts);
  std::mt19937_64 rng(seed);
  PointCloud cloud = detail::MeasureGrid(caster, spec, config.scan.noise, T_world_sensor, rng);
  cloud.ring.resize(cloud.size());
  for (std::uint32_t v = 0; v < rows; ++v)
    for (std::uint32_t u = 0; u < spec.width; ++u)
      cloud.ring[cloud.Index(u, v)] = static_cast<std::uint16_t>(v);
  return cloud;
}

}  // namespace facet::sensor
