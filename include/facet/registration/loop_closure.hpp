#pragma once
/// \file Loop closures for the pose graph: pairs of non-consecutive scans whose estimated poses
/// are close, confirmed by ICP (converged, with enough overlap). Seed 003's simultaneous matching
/// relates every scan to all overlapping ones, not only to its predecessor.
#include <cstddef>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/registration/icp.hpp"
#include "facet/registration/pose_graph.hpp"

namespace facet::registration {

struct LoopClosureConfig {
  double max_distance_m = 1.0;     ///< [m], > 0: candidate pairs' estimated positions at most this far apart
  double max_angle_deg = 30.0;     ///< [deg], in (0, 180]: ... and turned at most this much
  std::size_t min_gap = 3;         ///< [frames], >= 2: only pairs at least this many frames apart
  std::size_t max_per_frame = 2;   ///< [-], >= 1: ICP tries per frame (nearest candidates first)
  double min_overlap = 0.5;        ///< [-], (0, 1]: matched share of the source an accepted closure needs
  IcpConfig icp;                   ///< the confirming ICP (its start: the estimated relative pose)
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const LoopClosureConfig& config);

/// Edges {from = j, to = i, T_j_i} for each confirmed pair j < i; `poses` are T_world_i estimates,
/// one per frame (std::invalid_argument otherwise).
std::vector<PoseGraphEdge> FindLoopClosures(const std::vector<PointCloud>& frames, const std::vector<Pose3>& poses,
                                            const LoopClosureConfig& config = {});

}  // namespace facet::registration
