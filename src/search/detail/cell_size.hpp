// The cell side of the sorted grid (neighbor_table.cpp): occupancy from a strided sample, and the
// exact k-th distances of a sample that decide for any side whether 3×3×3 blocks settle.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "block_search.hpp"
#include "sorted_grid.hpp"

namespace facet::search::detail {

/// Points per cell of side h as seen from a random point (Σc²/Σc), estimated on an evenly
/// strided sample of at most ~32 k points: with a sample fraction 1/s a cell of c points shows
/// about c/s of them, and s·Σc_s(c_s − 1)/Σc_s + 1 is unbiased under that thinning.
double PointsPerCell(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& valid,
                     const GridFrame& frame);

/// The cell side at which a cell holds about `target` points (see PointsPerCell), in
/// [radius / max_subdivision, radius]. Occupancy scales as h^D, D = 2 on a thin surface, up to 3
/// in a noisy slab seen at a scale below its thickness: D starts at 2 and is re-estimated from
/// each pair of trials (a secant in log-log), a few sample sorts in all.
double ChooseCellSize(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& valid,
                      const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius, double target,
                      std::uint32_t max_subdivision);

/// A sample point of the cell-size check: its position and its exact k-th nearest squared
/// distance within the radius (+inf when fewer than k are within it).
struct KthSample {
  std::array<float, 3> p{};
  float kth_d2 = std::numeric_limits<float>::infinity();
};

/// The exact k-th neighbour distance of an evenly strided sample of ~1000 sorted points (in sorted
/// order). The k-th distance decides for any cell side whether the point's 3×3×3 block settles
/// (WidenedShare), so the check needs no grid per trial side.
std::vector<KthSample> SampleKth(const SortedGrid& grid, double radius, float r2, TopK& best, Block& block);

/// The share of the sample whose 3×3×3 block in a grid of this frame would not settle (Settled):
/// the block then holds every point within b, its distance to the block's faces, so it settles
/// exactly when b >= radius or the k-th distance is below b.
double WidenedShare(const std::vector<KthSample>& sample, const GridFrame& frame, double radius);

}  // namespace facet::search::detail
