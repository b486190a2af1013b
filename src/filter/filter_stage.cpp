// The chained filter stage: range gate → amplitude → depth edges → median, fused on one range
// image (the ranges are computed once and the points moved once, whatever the number of steps).
#include "facet/filter/filter_stage.hpp"

#include <cmath>
#include <utility>

namespace facet::filter {
namespace {
std::size_t CountFinite(const std::vector<float>& range) {
  std::size_t n = 0;
  for (float r : range) n += std::isnan(r) ? 0 : 1;
  return n;
}
}  // namespace

void Validate(const FilterStageConfig& c) {
  Validate(c.amplitude_config);
  Validate(c.depth_edge_config);
  Validate(c.median_config);
  Validate(c.range_gate_config);
}

FilterStageResult FilterRangeImage(const PointCloud& cloud, std::vector<float>& range,
                                   const FilterStageConfig& config) {
  std::vector<float> scratch;
  return FilterRangeImage(cloud, range, config, scratch);
}

FilterStageResult FilterRangeImage(const PointCloud& cloud, std::vector<float>& range,
                                   const FilterStageConfig& config, std::vector<float>& out) {
  Validate(config);
  FilterStageResult r;
  r.input_valid = CountFinite(range);
  if (cloud.empty()) {
    r.status = FilterStatus::kEmpty;
    return r;
  }
  auto note = [&r](const FilterResult& step, std::size_t& removed) {
    removed = step.removed;
    if (step.status != FilterStatus::kOk && r.status == FilterStatus::kOk) r.status = step.status;
  };
  auto skip = [&r](FilterStatus status) {
    if (r.status == FilterStatus::kOk) r.status = status;
  };
  if (config.range_gate) note(GateRanges(range, config.range_gate_config), r.removed_range_gate);
  if (config.amplitude) {
    if (cloud.intensity.size() == cloud.size())
      note(AmplitudeOfRanges(range, cloud.intensity, config.amplitude_config), r.removed_amplitude);
    else
      skip(FilterStatus::kNoAmplitude);
  }
  if ((config.depth_edges || config.median) && !cloud.organized()) {
    skip(FilterStatus::kNotOrganized);
  } else {
    if (config.depth_edges) {
      note(DepthEdgesOfRanges(range, cloud.width, cloud.height, config.depth_edge_config, out),
           r.removed_depth_edges);
      std::swap(range, out);
    }
    if (config.median) {
      note(MedianOfRanges(range, cloud.width, cloud.height, config.median_config, out), r.removed_median);
      std::swap(range, out);
    }
  }
  r.output_valid = CountFinite(range);
  return r;
}

FilterStageResult RunFilterStage(PointCloud& cloud, const FilterStageConfig& config) {
  const std::vector<float> before = RangeImage(cloud);
  std::vector<float> after = before;
  const FilterStageResult r = FilterRangeImage(cloud, after, config);
  MoveToRanges(cloud, before, after);
  return r;
}

}  // namespace facet::filter
