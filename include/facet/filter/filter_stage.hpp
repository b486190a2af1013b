#pragma once
/// \file The chained range-image filter stage of the field pipeline: range gate → amplitude →
/// depth edges → median (each can be switched off). The gate runs first: it is per pixel, the
/// cheapest, and leaves the window filters less to do.
#include "facet/filter/range_filters.hpp"

namespace facet::filter {

struct FilterStageConfig {
  bool amplitude = true;    ///< run FilterAmplitude
  bool depth_edges = true;  ///< run RemoveDepthEdges
  bool median = true;       ///< run FilterMedian
  bool range_gate = false;  ///< run GateRange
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

/// Runs the enabled filters in order on `cloud` in place (a window filter sees the pixels the
/// gate removed as invalid). A step that cannot run on this cloud
/// (no amplitude, not organized) is skipped and its status reported; the others still run.
FilterStageResult RunFilterStage(PointCloud& cloud, const FilterStageConfig& config = {});

/// The same stage on the range image of `cloud` (RangeImage; filtered in place, NaN = removed):
/// the points are not touched, so two branches can filter one frame without copying it, and
/// MoveToRanges applies a branch's result. `cloud` gives the size and the amplitudes.
FilterStageResult FilterRangeImage(const PointCloud& cloud, std::vector<float>& range,
                                   const FilterStageConfig& config = {});
/// The same with the window filters' working image in `scratch` (reused across frames).
FilterStageResult FilterRangeImage(const PointCloud& cloud, std::vector<float>& range,
                                   const FilterStageConfig& config, std::vector<float>& scratch);

}  // namespace facet::filter
