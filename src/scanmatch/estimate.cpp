#include "facet/scanmatch/estimate.hpp"

namespace facet::scanmatch {

EstimateResult EstimatePoses(const std::vector<ScanPoints>& scans, const std::vector<Pose2>& odometry,
                             const Pose2& start, const MappingConfig& mapping, const LoopClosureConfig& loops,
                             bool loop_closure) {
  EstimateResult r;
  r.mapping = MapIncrementally(scans, odometry, start, mapping);
  r.poses = r.mapping.poses;
  r.loop_closure = loop_closure;
  if (!loop_closure) return r;
  LoopClosureConfig c = loops;
  c.match.method = mapping.match.method;
  c.match.max_iterations = mapping.match.max_iterations;
  r.loops = CloseLoops(scans, r.poses, c);
  r.poses = r.loops.poses;
  return r;
}

}  // namespace facet::scanmatch
