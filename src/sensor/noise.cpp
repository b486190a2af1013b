#include "facet/sensor/noise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"

namespace facet::sensor {

void Validate(const NoiseConfig& c) {
  RequireConfig("NoiseConfig", c.sigma_near_m >= 0.0 && std::isfinite(c.sigma_near_m), "sigma_near_m",
                c.sigma_near_m, ">= 0");
  RequireConfig("NoiseConfig", c.range_near_m > 0.0 && std::isfinite(c.range_near_m), "range_near_m",
                c.range_near_m, "> 0");
  RequireConfig("NoiseConfig", c.sigma_far_m >= 0.0 && std::isfinite(c.sigma_far_m), "sigma_far_m",
                c.sigma_far_m, ">= 0");
  RequireConfig("NoiseConfig", c.range_far_m > c.range_near_m && std::isfinite(c.range_far_m), "range_far_m",
                c.range_far_m, "> range_near_m");
  RequireConfig("NoiseConfig", c.kinect_sigma0_m >= 0.0 && std::isfinite(c.kinect_sigma0_m),
                "kinect_sigma0_m", c.kinect_sigma0_m, ">= 0");
  RequireConfig("NoiseConfig", c.kinect_quadratic_per_m >= 0.0 && std::isfinite(c.kinect_quadratic_per_m),
                "kinect_quadratic_per_m", c.kinect_quadratic_per_m, ">= 0");
  RequireConfig("NoiseConfig", std::isfinite(c.kinect_z0_m), "kinect_z0_m", c.kinect_z0_m, "finite");
  RequireConfig("NoiseConfig", c.outlier_fraction >= 0.0 && c.outlier_fraction <= 1.0, "outlier_fraction",
                c.outlier_fraction, "in [0, 1]");
  RequireConfig("NoiseConfig", c.mixed_pixel_probability >= 0.0 && c.mixed_pixel_probability <= 1.0,
                "mixed_pixel_probability", c.mixed_pixel_probability, "in [0, 1]");
  RequireConfig("NoiseConfig", c.depth_edge_m > 0.0 && std::isfinite(c.depth_edge_m), "depth_edge_m",
                c.depth_edge_m, "> 0");
  RequireConfig("NoiseConfig", c.amplitude_at_1m >= 0.0 && std::isfinite(c.amplitude_at_1m),
                "amplitude_at_1m", c.amplitude_at_1m, ">= 0");
  RequireConfig("NoiseConfig", c.amplitude_noise >= 0.0 && std::isfinite(c.amplitude_noise),
                "amplitude_noise", c.amplitude_noise, ">= 0");
}

double NoiseSigma(const NoiseConfig& c, double value_m) {
  switch (c.model) {
    case RangeNoiseModel::kNone:
      return 0.0;
    case RangeNoiseModel::kLinearRange: {
      const double slope = (c.sigma_far_m - c.sigma_near_m) / (c.range_far_m - c.range_near_m);
      return std::max(0.0, c.sigma_near_m + slope * (value_m - c.range_near_m));
    }
    case RangeNoiseModel::kKinectAxial: {
      const double dz = value_m - c.kinect_z0_m;
      return c.kinect_sigma0_m + c.kinect_quadratic_per_m * dz * dz;
    }
  }
  return 0.0;
}

NoiseConfig Noiseless() {
  NoiseConfig c;
  c.model = RangeNoiseModel::kNone;
  c.outlier_fraction = 0.0;
  c.mixed_pixel_probability = 0.0;
  c.amplitude_noise = 0.0;
  return c;
}

}  // namespace facet::sensor
