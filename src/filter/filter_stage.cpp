// The chained filter stage: range gate → amplitude → depth edges → median.
#include "facet/filter/filter_stage.hpp"

namespace facet::filter {

void Validate(const FilterStageConfig& c) {
  Validate(c.amplitude_config);
  Validate(c.depth_edge_config);
  Validate(c.median_config);
  Validate(c.range_gate_config);
}

FilterStageResult RunFilterStage(PointCloud& cloud, const FilterStageConfig& config) {
  Validate(config);
  FilterStageResult r;
  r.input_valid = cloud.CountValid();
  if (cloud.empty()) {
    r.status = FilterStatus::kEmpty;
    return r;
  }
  auto note = [&r](const FilterResult& step, std::size_t& removed) {
    removed = step.removed;
    if (step.status != FilterStatus::kOk && r.status == FilterStatus::kOk) r.status = step.status;
  };
  if (config.range_gate) note(GateRange(cloud, config.range_gate_config), r.removed_range_gate);
  if (config.amplitude) note(FilterAmplitude(cloud, config.amplitude_config), r.removed_amplitude);
  if (config.depth_edges) note(RemoveDepthEdges(cloud, config.depth_edge_config), r.removed_depth_edges);
  if (config.median) note(FilterMedian(cloud, config.median_config), r.removed_median);
  r.output_valid = cloud.CountValid();
  return r;
}

}  // namespace facet::filter
