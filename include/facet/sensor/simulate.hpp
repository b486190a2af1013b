#pragma once
/// \file One frame of a simulated sensor: rays cast from T_world_sensor into a scene, noise
/// applied (see noise.hpp), points returned in the sensor frame.
///
/// Every cloud carries ground truth per point as extra fields "plane_id", "object_id" and
/// "class" (FieldType::kUInt32; 0 for invalid points, outliers and mixed pixels); invalid
/// points are NaN. cloud.sensor_pose stays identity (points are in frame "sensor"); the pose
/// of the frame is the T_world_sensor passed in. Randomness: one std::mt19937_64 seeded with
/// `seed`, so equal inputs give identical clouds (use FrameSeed for sequences).
///
/// With `true_normals` in the sensor's config, cloud.normals holds the unit normal of the surface
/// each ray hit (sensor frame, facing the sensor) where the point has ground truth, NaN elsewhere
/// (invalid points, outliers, mixed pixels): the known normals of seed 002 §3.1.4.
#include <cstdint>

#include "facet/core/laser_scan.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/sensors.hpp"

namespace facet::sensor {

/// Seed of frame `frame_index` of a sequence simulated with `seed` (SplitMix64 mixing).
std::uint64_t FrameSeed(std::uint64_t seed, std::uint64_t frame_index);

/// An organized (width·K × height·K) range image with cloud.intrinsics = IntrinsicsOf(config);
/// pixel (u, v) looks along intrinsics.RayThroughPixel(u, v). ToF presets also fill
/// cloud.intensity with the amplitude image (0 where invalid).
PointCloud SimulateRangeCamera(const RayCaster& caster, const RangeCameraConfig& config,
                               const Pose3& T_world_sensor, std::uint64_t seed);

/// A 2D scan and the same beams as a one-row cloud (width = beams, NaN for no return).
struct Laser2DFrame {
  LaserScan2D scan;  ///< ranges (max_range_m for no return); robot_pose = x, y, yaw of the sensor
  PointCloud cloud;
};
Laser2DFrame SimulateLaser2D(const RayCaster& caster, const Laser2DConfig& config,
                             const Pose3& T_world_sensor, std::uint64_t seed);

/// An organized cloud of TiltRows(config) rows × BeamCount(config.scan) columns; ring = row.
PointCloud SimulateLaser3D(const RayCaster& caster, const Laser3DConfig& config, const Pose3& T_world_sensor,
                           std::uint64_t seed);

}  // namespace facet::sensor
