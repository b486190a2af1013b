#pragma once
/// \file Range noise of a sensor: σ(r) = a + b·r + c·r² (1σ, along the ray), as used by the
/// noise-aware segmentation thresholds. Linear models fit time-of-flight cameras and laser
/// scanners (seed 002 §4.3.1), the quadratic term Kinect-class structured light.
namespace facet {

struct RangeNoiseModel {
  double a_m = 0.004;    ///< a [m], >= 0: constant term
  double b = 0.002;      ///< b [m/m], >= 0: linear term
  double c_per_m = 0.0;  ///< c [1/m], >= 0: quadratic term

  /// σ(r) [m] for a range r [m] (r < 0 is treated as 0).
  double Sigma(double range_m) const {
    const double r = range_m > 0.0 ? range_m : 0.0;
    return a_m + (b + c_per_m * r) * r;
  }

  /// SwissRanger SR-3000 / SR4000 class ToF camera: 6 mm at 1 m, 10 mm at 3 m.
  static RangeNoiseModel TimeOfFlight() { return {0.004, 0.002, 0.0}; }
  /// Kinect / Xtion class structured light, including depth quantisation: ≈ 2.9 mm at 1 m,
  /// 7.5 mm at 2 m, 30 mm at 4 m (σ grows with r²).
  static RangeNoiseModel Kinect() { return {0.0015, 0.0, 0.0015}; }
  /// Scanning laser, seed 002 §4.3.1: 3.7 mm at 1 m to 12.5 mm at 60 m.
  static RangeNoiseModel Laser() { return {0.00355, 0.000149, 0.0}; }
};

/// Throws std::invalid_argument naming the field when a coefficient is NaN or negative, or when
/// the model is identically zero.
void Validate(const RangeNoiseModel& model);

}  // namespace facet
