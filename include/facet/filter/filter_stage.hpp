#pragma once
/// \file The chained range-image filter stage of the field pipeline: amplitude → depth edges →
/// median → range gate (each can be switched off).
#include "facet/filter/range_filters.hpp"

namespace facet::filter {

struct FilterStageConfig {
  bool amplitude = true;     ///< run FilterAmplitude
  bool depth_edges = true;   ///< run RemoveDepthEdges
  bool median = true;        ///< run FilterMedian
  bool range_gate = false;   ///< run GateRange (the obstacle branch gates its own copy)
  AmplitudeFilterConfig amplitude_config;
  DepthEdgeConfig depth_edge_config;
  MedianFilterConfig median_config;
  RangeGateConfig range_gate_config;
};
void Validate(const FilterStageConfig& config);

struct FilterStageResult {
  FilterStatus status = FilterStatus::kOk;  ///< first non-ok status of a step (the step is skipped)
  std::size_t input_valid = 0;
  std::size_t output_valid = 0;
  std::size_t removed_amplitude = 0, removed_depth_edges = 0, removed_median = 0, removed_range_gate = 0;
};

/// Runs the enabled filters in order on `cloud` in place. A step that cannot run on this cloud
/// (no amplitude, not organized) is skipped and its status reported; the others still run.
FilterStageResult RunFilterStage(PointCloud& cloud, const FilterStageConfig& config = {});

}  // namespace facet::filter
