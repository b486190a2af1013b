#pragma once
/// \file Seed 001 §3.1 (Hähnel, Burgard, Thrun 2003): region growing restarted from several random
/// seed points per round; only the largest region of the round is kept, and rounds repeat until
/// no region of more than θ points can be found. Regions grow by seed 000's tests (GrowThresholds).
/// Seed 001's own values: δ = 0.3 m, γ = 0.1 m (its ε = 2.8 is in units the paper does not state).
#include <cstdint>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/region_growing.hpp"

namespace facet {

struct GrowLargestConfig {
  GrowThresholds thresholds;
  std::size_t seeds_per_round = 8;    ///< [-], >= 1: regions grown per round, the largest is kept
  std::size_t max_failed_rounds = 3;  ///< [-], >= 1: stop after this many rounds in a row without a plane
  std::uint32_t cell_size_px = 8;     ///< organized clouds: see GrowConfig::cell_size_px
  std::size_t max_neighbors = 8;      ///< unorganized clouds: see GrowConfig::max_neighbors
  std::uint64_t seed = 0;             ///< seeds the random seed points
  bool refine_boundaries = true;      ///< see GrowConfig::refine_boundaries
  bool merge_coplanar = true;         ///< see GrowConfig::merge_coplanar
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const GrowLargestConfig& config);

/// Organized clouds use the 8-neighbourhood, others the k nearest within δ (a voxel grid).
SegmentationResult GrowLargestPlanes(const PointCloud& cloud, const GrowLargestConfig& config = {});

}  // namespace facet
