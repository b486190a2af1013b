#pragma once
/// \file The whole 2D pose estimate of a log: incremental mapping (mapping.hpp), then, unless
/// switched off, loop closure and the pose graph (loop_closure.hpp) on its poses. The closing
/// matches use the mapping's match method and iteration limit.
#include <vector>

#include "facet/scanmatch/loop_closure.hpp"
#include "facet/scanmatch/mapping.hpp"

namespace facet::scanmatch {

struct EstimateResult {
  MappingResult mapping;      ///< the incremental result (mapping.poses before loop closure)
  bool loop_closure = false;  ///< loop closure ran
  LoopClosureResult loops;    ///< empty unless loop_closure
  std::vector<Pose2> poses;   ///< the final poses
};

EstimateResult EstimatePoses(const std::vector<ScanPoints>& scans, const std::vector<Pose2>& odometry,
                             const Pose2& start, const MappingConfig& mapping, const LoopClosureConfig& loops,
                             bool loop_closure);

}  // namespace facet::scanmatch
