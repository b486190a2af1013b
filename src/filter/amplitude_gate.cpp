// Amplitude thresholds and the range gate: per-pixel tests, no neighbourhood.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "facet/core/validate.hpp"
#include "facet/filter/range_filters.hpp"

namespace facet::filter {
namespace {
constexpr float kInvalidRange = std::numeric_limits<float>::quiet_NaN();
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

void RangeImage(const PointCloud& cloud, std::vector<float>& out) {
  out.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    out[i] = p.allFinite() ? p.norm() : kInvalidRange;
  }
}

std::vector<float> RangeImage(const PointCloud& cloud) {
  std::vector<float> r;
  RangeImage(cloud, r);
  return r;
}

void MoveToRanges(PointCloud& cloud, const std::vector<float>& before, const std::vector<float>& after) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float b = before[i], a = after[i];
    if (std::isnan(b) || a == b) continue;
    if (std::isnan(a))
      cloud.points[i] = kInvalid;
    else
      cloud.points[i] *= a / b;
  }
}

FilterResult GateRanges(std::vector<float>& range, const RangeGateConfig& config) {
  FilterResult r;
  const auto lo = static_cast<float>(config.min_range_m), hi = static_cast<float>(config.max_range_m);
  for (float& x : range)
    if (x < lo || x > hi) {  // false for NaN: invalid pixels stay as they are
      x = kInvalidRange;
      ++r.removed;
    }
  return r;
}

FilterResult AmplitudeOfRanges(std::vector<float>& range, const std::vector<float>& amplitude,
                               const AmplitudeFilterConfig& config) {
  FilterResult r;
  for (std::size_t i = 0; i < range.size(); ++i) {
    if (std::isnan(range[i])) continue;
    const double a = amplitude[i];
    if (!(a >= config.min_amplitude && a <= config.max_amplitude)) {  // NaN amplitude is dropped too
      range[i] = kInvalidRange;
      ++r.removed;
    }
  }
  return r;
}

FilterResult FilterAmplitude(PointCloud& cloud, const AmplitudeFilterConfig& config) {
  Validate(config);
  if (cloud.empty()) return {FilterStatus::kEmpty, 0, 0};
  if (cloud.intensity.size() != cloud.size()) return {FilterStatus::kNoAmplitude, 0, 0};
  std::vector<float> range = RangeImage(cloud);
  const std::vector<float> before = range;
  const FilterResult r = AmplitudeOfRanges(range, cloud.intensity, config);
  MoveToRanges(cloud, before, range);
  return r;
}

FilterResult GateRange(PointCloud& cloud, const RangeGateConfig& config) {
  Validate(config);
  if (cloud.empty()) return {FilterStatus::kEmpty, 0, 0};
  std::vector<float> range = RangeImage(cloud);
  const std::vector<float> before = range;
  const FilterResult r = GateRanges(range, config);
  MoveToRanges(cloud, before, range);
  return r;
}

}  // namespace facet::filter
