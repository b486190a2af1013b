#pragma once
/// \file Estimates a cloud's range noise σ(r) from the cloud itself, for the noise-aware
/// segmentation thresholds when the sensor is not known.
///
/// Range images: in s×s pixel patches the range is fitted linearly over the pixel grid; the
/// residual sum of squares of n pixels follows σ²·χ²(n − 3), so the median over patches at similar
/// range gives σ² = median(RSS) / median(χ²(n − 3)): the noise along the ray, as RangeNoiseModel
/// defines it. Unorganized clouds: a point and its k nearest neighbours are fitted with a plane,
/// n·λ1 (λ1: smallest eigenvalue of the patch covariance) takes the place of the RSS; that is the
/// noise along the surface normal, below the noise along the ray at oblique incidence, and it is
/// underestimated where the noise is not small against the patch's extent (dense, noisy data).
/// Patches across edges or on curved parts have larger residuals and only move the median while
/// they are under half of a range bin. The bins' σ are then fitted with σ(r) = a + b·r + c·r²
/// (a, b, c >= 0, least squares relative to σ).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/noise_model.hpp"

namespace facet {

struct NoiseEstimationConfig {
  std::uint32_t patch_px = 5;       ///< organized clouds: patch side [px], 3..16
  std::size_t patch_points = 16;    ///< unorganized clouds: points per patch (k nearest), 6..64
  std::size_t max_patches = 20000;  ///< [-], >= 16: patches used at most (spread evenly over the cloud)
  std::size_t range_bins = 8;       ///< [-], 1..64: bins of equal patch counts along the range
  double min_sigma_m = 0.0005;      ///< [m], > 0: floor of the estimated σ (noiseless synthetic data)
};
/// Throws std::invalid_argument naming the field.
void Validate(const NoiseEstimationConfig& config);

struct NoiseBin {
  double range_m = 0.0;  ///< median range of the bin's patches [m]
  double sigma_m = 0.0;  ///< σ estimated in the bin [m]
  std::size_t patches = 0;
};

struct NoiseEstimate {
  bool valid = false;           ///< false: too few patches (fewer than 16 fitted); model is then the default
  RangeNoiseModel model;        ///< the fitted σ(r), floored at min_sigma_m
  std::vector<NoiseBin> bins;   ///< the per-bin estimates the model was fitted to, nearest first
  std::size_t patches = 0;      ///< patches fitted
};

/// Ranges are measured from cloud.sensor_pose's translation (the sensor origin).
NoiseEstimate EstimateRangeNoise(const PointCloud& cloud, const NoiseEstimationConfig& config = {});

}  // namespace facet
