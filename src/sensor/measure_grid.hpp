#pragma once
// Shared core of every simulated sensor (internal): cast a grid of rays, then apply mixed
// pixels, range noise, outliers and the validity interval, in that order.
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
  std::vector<Eigen::Vector3d> directions;  ///< sensor frame, unit, row-major (v·width + u)
  bool along_z = false;      ///< the measured value is the depth z of the sensor frame, else the range
  double min_value_m = 0.0;  ///< valid interval of the measured value
  double max_value_m = 0.0;
  bool amplitude = false;
};

struct GridResult {
  std::vector<double> range_m;   ///< measured range along each ray; NaN = invalid
  std::vector<Labels> labels;    ///< zero labels where invalid, mixed or outlier
  std::vector<float> amplitude;  ///< empty unless spec.amplitude
};

GridResult MeasureGrid(const RayCaster& caster, const GridSpec& spec, const NoiseConfig& noise,
                       const Pose3& T_world_sensor, std::mt19937_64& rng);

/// Fills points (range along each direction) and the ground-truth extra fields of `cloud`,
/// which must already have width·height points.
void FillCloud(const GridSpec& spec, const GridResult& result, PointCloud& cloud);

}  // namespace facet::sensor::detail
