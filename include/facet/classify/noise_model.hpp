#pragma once
/// \file The sensor noise model σn(range) of seed 002 §4.3.1: the standard deviation of a range
/// measurement as a function of the distance from the sensor, linear between two calibration
/// points and held constant outside them.
namespace facet::classify {

struct RangeNoiseConfig {
  double sigma_near_m = 0.0037;  ///< [m], > 0: σn at range_near_m (seed 002: 0.0037 m at 1 m)
  double range_near_m = 1.0;     ///< [m], >= 0
  double sigma_far_m = 0.0125;   ///< [m], > 0: σn at range_far_m (seed 002: 0.0125 m at 60 m)
  double range_far_m = 60.0;     ///< [m], > range_near_m
};
/// Throws std::invalid_argument naming the field.
void Validate(const RangeNoiseConfig& config);

/// σn [m] at `range_m` (a NaN range gives the far value, the pessimistic one).
double NoiseSigma(const RangeNoiseConfig& config, double range_m);

}  // namespace facet::classify
