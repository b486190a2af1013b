#pragma once
// Shared core of every simulated sensor (internal): cast a grid of rays, then apply mixed
// pixels, range noise, outliers and the validity interval, in that order, writing the points,
// the amplitude and the ground truth straight into the cloud (frames of 10^7 rays and more must
// fit in memory: about 84 bytes per ray in all).
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/sensor/noise.hpp"
#include "facet/sensor/ray_caster.hpp"

namespace facet::sensor::detail {

struct GridSpec {
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::vector<Eigen::Vector3f> directions;  ///< sensor frame, unit, row-major (v·width + u)
  bool along_z = false;      ///< the measured value is the depth z of the sensor frame, else the range
  double min_value_m = 0.0;  ///< valid interval of the measured value
  double max_value_m = 0.0;
  bool amplitude = false;  ///< fill cloud.intensity
  bool true_normals = false;  ///< fill cloud.normals with the hit surfaces' normals (NaN without ground truth)
};

/// Returns an organized width × height cloud (height 1 for a single scan line) with NaN for
/// invalid points and the extra fields plane_id, object_id, class.
PointCloud MeasureGrid(const RayCaster& caster, const GridSpec& spec, const NoiseConfig& noise,
                       const Pose3& T_world_sensor, std::mt19937_64& rng);

}  // namespace facet::sensor::detail
