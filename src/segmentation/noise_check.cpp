#include "facet/segmentation/noise_check.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace facet {

void Validate(const NoiseModelCheckConfig& config) {
  if (!(config.tolerance > 1.0) || !std::isfinite(config.tolerance))
    throw std::invalid_argument("NoiseModelCheckConfig.tolerance must be finite and > 1, got " +
                                std::to_string(config.tolerance));
  Validate(config.estimation);
}

NoiseModelCheck CheckNoiseModel(const PointCloud& cloud, const RangeNoiseModel& model,
                                const NoiseModelCheckConfig& config) {
  Validate(config);
  Validate(model);
  NoiseModelCheck check;
  const NoiseEstimate estimate = EstimateRangeNoise(cloud, config.estimation);
  if (!estimate.valid || estimate.bins.empty()) return check;
  struct Entry {
    double ratio;
    const NoiseBin* bin;
  };
  std::vector<Entry> entries;
  for (const NoiseBin& b : estimate.bins) {
    const double s = model.Sigma(b.range_m);
    if (s > 0.0) entries.push_back({b.sigma_m / s, &b});
  }
  if (entries.empty()) return check;
  const auto mid = entries.begin() + static_cast<std::ptrdiff_t>(entries.size() / 2);
  std::nth_element(entries.begin(), mid, entries.end(),
                   [](const Entry& a, const Entry& b) { return a.ratio < b.ratio; });
  check.valid = true;
  check.ratio = mid->ratio;
  check.range_m = mid->bin->range_m;
  check.cloud_sigma_m = mid->bin->sigma_m;
  check.model_sigma_m = model.Sigma(mid->bin->range_m);
  check.underestimates = check.ratio > config.tolerance;
  return check;
}

}  // namespace facet
