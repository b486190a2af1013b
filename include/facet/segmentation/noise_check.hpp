#pragma once
/// \file Does a named noise model fit a cloud? The noise-aware thresholds trust σ(r): a model that
/// underestimates the sensor's noise rejects real surfaces (RANSAC + ICP's one-surface check
/// accepts a plane only up to max_normalized_mse, 1.5, of the model's σ²). This compares the model
/// with EstimateRangeNoise's per-range-bin estimate. Only the one direction is judged: the
/// estimate reads low where surfaces are seen obliquely (only σ·cos(incidence) shows) and at near
/// range on quantised depth (0.33 of the Kinect model on an mOSD frame at 0.8 m), so a ratio
/// above the tolerance is firm evidence and one below 1 is not.
#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/noise_estimation.hpp"
#include "facet/segmentation/noise_model.hpp"

namespace facet {

struct NoiseModelCheckConfig {
  /// [-], > 1: the model underestimates when the cloud's σ is more than this times the model's
  /// (σ² then more than 2.25×: beyond RANSAC + ICP's one-surface limit of 1.5).
  double tolerance = 1.5;
  NoiseEstimationConfig estimation;
};
/// Throws std::invalid_argument naming the field.
void Validate(const NoiseModelCheckConfig& config);

struct NoiseModelCheck {
  bool valid = false;             ///< false: too little data to estimate the cloud's noise (no verdict)
  double ratio = 1.0;             ///< median over the estimate's range bins of σ_cloud / σ_model [-]
  double range_m = 0.0;           ///< range of the median bin [m]
  double cloud_sigma_m = 0.0;     ///< σ estimated from the cloud at range_m [m]
  double model_sigma_m = 0.0;     ///< the model's σ at range_m [m]
  bool underestimates = false;    ///< ratio > tolerance
};

NoiseModelCheck CheckNoiseModel(const PointCloud& cloud, const RangeNoiseModel& model,
                                const NoiseModelCheckConfig& config = {});

}  // namespace facet
