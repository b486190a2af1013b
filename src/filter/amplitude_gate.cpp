// Amplitude thresholds and the range gate: per-pixel tests, no neighbourhood.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"
#include "facet/filter/range_filters.hpp"

namespace facet::filter {
namespace {
const Eigen::Vector3f kInvalid = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());

}  // namespace

const char* ToString(FilterStatus status) {
  switch (status) {
    case FilterStatus::kOk:
      return "ok";
    case FilterStatus::kNotOrganized:
      return "not_organized";
    case FilterStatus::kNoAmplitude:
      return "no_amplitude";
    case FilterStatus::kEmpty:
      return "empty";
  }
  return "unknown";
}

void Validate(const AmplitudeFilterConfig& c) {
  RequireConfig("AmplitudeFilterConfig", c.min_amplitude >= 0 && std::isfinite(c.min_amplitude),
                "min_amplitude", c.min_amplitude, ">= 0");
  RequireConfig("AmplitudeFilterConfig", c.max_amplitude > c.min_amplitude && !std::isnan(c.max_amplitude),
                "max_amplitude", c.max_amplitude, "> min_amplitude");
}

void Validate(const RangeGateConfig& c) {
  RequireConfig("RangeGateConfig", c.min_range_m >= 0 && std::isfinite(c.min_range_m), "min_range_m",
                c.min_range_m, ">= 0");
  RequireConfig("RangeGateConfig", c.max_range_m > c.min_range_m && !std::isnan(c.max_range_m), "max_range_m",
                c.max_range_m, "> min_range_m");
}

FilterResult FilterAmplitude(PointCloud& cloud, const AmplitudeFilterConfig& config) {
  Validate(config);
  FilterResult r;
  if (cloud.empty()) return {FilterStatus::kEmpty, 0, 0};
  if (cloud.intensity.size() != cloud.size()) return {FilterStatus::kNoAmplitude, 0, 0};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    const double a = cloud.intensity[i];
    if (!(a >= config.min_amplitude && a <= config.max_amplitude)) {  // NaN amplitude is dropped too
      cloud.points[i] = kInvalid;
      ++r.removed;
    }
  }
  return r;
}

FilterResult GateRange(PointCloud& cloud, const RangeGateConfig& config) {
  Validate(config);
  FilterResult r;
  if (cloud.empty()) return {FilterStatus::kEmpty, 0, 0};
  const double min2 = config.min_range_m * config.min_range_m, max2 = config.max_range_m * config.max_range_m;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    const double r2 = cloud.points[i].cast<double>().squaredNorm();
    if (r2 < min2 || r2 > max2) {
      cloud.points[i] = kInvalid;
      ++r.removed;
    }
  }
  return r;
}

}  // namespace facet::filter
