#include "facet/classify/noise_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"

namespace facet::classify {

void Validate(const RangeNoiseConfig& c) {
  RequireConfig("RangeNoiseConfig", c.sigma_near_m > 0 && std::isfinite(c.sigma_near_m), "sigma_near_m",
                c.sigma_near_m, "> 0");
  RequireConfig("RangeNoiseConfig", c.sigma_far_m > 0 && std::isfinite(c.sigma_far_m), "sigma_far_m",
                c.sigma_far_m, "> 0");
  RequireConfig("RangeNoiseConfig", c.range_near_m >= 0 && std::isfinite(c.range_near_m), "range_near_m",
                c.range_near_m, ">= 0");
  RequireConfig("RangeNoiseConfig", c.range_far_m > c.range_near_m && std::isfinite(c.range_far_m),
                "range_far_m", c.range_far_m, "> range_near_m");
}

double NoiseSigma(const RangeNoiseConfig& c, double range_m) {
  if (!(range_m >= c.range_near_m)) return std::isnan(range_m) ? c.sigma_far_m : c.sigma_near_m;
  if (range_m >= c.range_far_m) return c.sigma_far_m;
  const double t = (range_m - c.range_near_m) / (c.range_far_m - c.range_near_m);
  return c.sigma_near_m + t * (c.sigma_far_m - c.sigma_near_m);
}

}  // namespace facet::classify
