#pragma once
/// \file Evaluation on voxels, as seed 002 §4 scores its classifications: the points are binned
/// in cubes, and each cube counts once with the majority of its points' classes.
#include <cstdint>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::classify {

/// One entry per voxel that holds at least one evaluated point (true class 1..3).
struct VoxelVotes {
  std::vector<std::uint32_t> predicted;  ///< majority prediction (0..3) of the evaluated points
  std::vector<std::uint32_t> truth;      ///< majority true class (1..3)
  std::size_t skipped_points = 0;        ///< invalid points, or beyond ±2^40 voxels of the origin
};

/// Bins `cloud`'s valid points in cubes of edge `voxel_m` [m] (> 0, finite; else
/// std::invalid_argument) aligned at the origin; `predicted` and `truth` hold class ids per point
/// (same length as the cloud, else std::invalid_argument; truth 0 = not evaluated). Ties go to the
/// lower class id. Voxels come in key order, so the result is deterministic.
VoxelVotes VoteInVoxels(const PointCloud& cloud, const std::vector<std::uint32_t>& predicted,
                        const std::vector<std::uint32_t>& truth, double voxel_m);

}  // namespace facet::classify
