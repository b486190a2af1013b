#pragma once
/// \file Merging of neighbouring coplanar regions, seed 001 §3.2: two polygons of the same plane
/// are combined when (1) they have exactly one sequence of common edges and (2) they do not
/// overlap; repeated until no pair qualifies. The result need not be convex.
///
/// On an organized cloud the regions' polygons are the label-grid contours (outline.hpp): two
/// regions share an edge where their pixels are 4-neighbours, they never overlap, and their
/// common edges form one sequence when, walking around the rings of either region, the run of
/// vertices whose other side belongs to the other region occurs exactly once. Merging two such
/// regions joins their outer rings along that sequence into one simple ring (no new hole), so the
/// merged outline is valid by construction. Each round merges disjoint pairs, longest common
/// sequence first, then recomputes the contours.
#include <cstdint>
#include <vector>

#include "facet/core/plane.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::polygon {

struct MergeConfig {
  double max_angle_deg = 3.0;   ///< [deg], (0, 90): max angle between the two planes' normals
  double max_offset_m = 0.03;   ///< [m], > 0: max distance of either region's centroid to the other's plane
  double max_merged_rms_m = 0.02;  ///< [m], > 0: max RMS point distance to the plane fitted to both
  std::uint32_t max_rounds = 64;   ///< [rounds], >= 1
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const MergeConfig& config);

struct RegionMergeResult {
  std::vector<std::uint32_t> labels;  ///< relabelled 1..planes.size(), 0 unchanged
  std::vector<Plane> planes;          ///< merged regions refitted to all their points
  std::vector<std::uint32_t> new_label_of;  ///< new_label_of[old − 1]: where old label k went
  std::size_t merges = 0;             ///< pairs merged
  std::uint32_t rounds = 0;
};

/// Needs an organized cloud (unorganized input is returned unchanged, merges = 0). Throws
/// std::invalid_argument when labels.size() != cloud.size() or a label exceeds planes.size().
RegionMergeResult MergeCoplanarRegions(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                                       const std::vector<Plane>& planes, const MergeConfig& config = {});

}  // namespace facet::polygon
