#pragma once
/// \file Measurement noise of the simulated range sensors.
///
/// Range noise: Gaussian along the measurement (radial distance for ToF cameras and lasers,
/// depth z for Kinect-class cameras) with a standard deviation that depends on the ideal value:
/// - kLinearRange: σ(r) linear in r through (range_near_m, sigma_near_m) and (range_far_m,
///   sigma_far_m), clamped at >= 0. Defaults from seed 002 §4.3.1 (laser calibration data):
///   σ = 0.0037 m at 1 m and 0.0125 m at 60 m, i.e. σ(r) ≈ 0.00355 m + 0.000149·r.
/// - kKinectAxial: σ_z(z) = kinect_sigma0_m + kinect_quadratic_per_m · (z − kinect_z0_m)², the
///   axial noise model of Nguyen, Izadi and Lovell (3DIMPVT 2012) for a Kinect at normal incidence.
/// - kNone: no range noise.
/// Mixed pixels: a pixel whose neighbour (4-neighbourhood of the sensor grid) lies farther than
/// depth_edge_m from the pixel's tangent plane straddles a depth discontinuity; with probability
/// mixed_pixel_probability it reads w·own + (1 − w)·neighbour, w ~ U(0, 1), along its own ray.
/// Outliers: with probability outlier_fraction a pixel reads a uniform random value within the
/// sensor's valid interval. Mixed pixels and outliers carry ground truth 0 (no surface).
/// Amplitude (ToF): A = amplitude_at_1m · cos(incidence) / r² + N(0, amplitude_noise), >= 0.
#include <cstdint>

namespace facet::sensor {

enum class RangeNoiseModel : std::uint8_t { kNone, kLinearRange, kKinectAxial };

struct NoiseConfig {
  RangeNoiseModel model = RangeNoiseModel::kLinearRange;  ///< see the file comment
  double sigma_near_m = 0.0037;            ///< [m], >= 0, σ at range_near_m (seed 002 §4.3.1)
  double range_near_m = 1.0;               ///< [m], > 0
  double sigma_far_m = 0.0125;             ///< [m], >= 0, σ at range_far_m (seed 002 §4.3.1)
  double range_far_m = 60.0;               ///< [m], > range_near_m
  double kinect_sigma0_m = 0.0012;         ///< [m], >= 0, Nguyen et al. 2012
  double kinect_quadratic_per_m = 0.0019;  ///< [1/m], >= 0, Nguyen et al. 2012
  double kinect_z0_m = 0.4;                ///< [m], Nguyen et al. 2012
  double outlier_fraction = 0.001;         ///< [-], [0, 1]
  double mixed_pixel_probability = 0.5;    ///< [-], [0, 1]
  double depth_edge_m = 0.05;              ///< [m], > 0, off-tangent-plane distance of an edge
  double amplitude_at_1m = 10000.0;        ///< [sensor units], >= 0, facing surface at 1 m
  double amplitude_noise = 50.0;           ///< [sensor units], >= 0, σ of the additive noise
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const NoiseConfig& config);

/// Standard deviation [m] of the range (kLinearRange) or depth (kKinectAxial) noise at the
/// ideal value `value_m` [m]; 0 for kNone.
double NoiseSigma(const NoiseConfig& config, double value_m);

/// A config without any noise, outliers or mixed pixels (amplitude stays, without its noise).
NoiseConfig Noiseless();

}  // namespace facet::sensor
