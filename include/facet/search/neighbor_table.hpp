#pragma once
/// \file The k nearest neighbours within a radius of every point of a cloud, from a sorted voxel
/// grid (no tree): the all-points query of unorganized region growing.
///
/// The valid points are sorted by the key of their cubic cell (side h, lexicographic z, y, x, a
/// stable radix sort), so a cell is an index range and the 3×3×3 block around a cell is nine
/// ranges of consecutive cells, found by cursors that only move forward while the cells are
/// visited in key order. For a point p the block covers every point within b(p) (the distance of
/// p to the block's faces, >= h); when the k-th nearest candidate is nearer than b(p), or b(p) >=
/// radius, the answer is exact. Otherwise (sparse places) the block grows ring by ring (rows
/// from forward-only cursors per row offset up to 8 rings, by binary search beyond) until that holds. Results are exact: the same sets as a brute-force
/// search, ties ordered by index.
///
/// h comes from the data: a sample of the points estimates how many share a cell of side h, and
/// h is shrunk from the radius (a secant on log occupancy against log h, which is 2 for a thin
/// surface and up to 3 for a noisy slab) until a cell holds about cell_occupancy·k points, within
/// [radius / max_subdivision, radius]. Memory O(n): the table (n·k indices), the sorted points
/// (16 bytes each) and the cell keys and offsets.
#include <cstdint>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::search {

inline constexpr std::uint32_t kNoNeighbor = 0xFFFFFFFFu;

struct NeighborTableConfig {
  std::size_t k = 8;               ///< [points], 1..64: neighbours per point
  float radius_m = 0.1f;           ///< [m], finite, > 0: neighbours are nearer than this (strict)
  /// [points per neighbour], > 0: target points per grid cell, times k (speed only: a ball of
  /// radius h then usually holds the k nearest, so the 3×3×3 block settles most points)
  double cell_occupancy = 0.4;
  /// [-], 1..1024: the cell side is at least radius / this (bounds the widened search of an
  /// isolated point to (2·this + 3)² rows)
  std::uint32_t max_subdivision = 16;
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const NeighborTableConfig& config);

struct NeighborTable {
  std::size_t k = 0;
  /// Row i (k entries) lists the nearest other valid points j with ‖p_j − p_i‖ < radius, nearest
  /// first (ties: lower index first), padded with kNoNeighbor. Invalid points get empty rows.
  std::vector<std::uint32_t> neighbors;
  float cell_size_m = 0.0f;      ///< h the grid used
  std::size_t widened = 0;       ///< points whose search needed more than the 3×3×3 block
  std::size_t candidates = 0;    ///< distances computed in all (the search's work)
};

/// Throws std::invalid_argument for an invalid config or a cloud of 2^32-1 points or more.
NeighborTable KNearestWithinRadius(const PointCloud& cloud, const NeighborTableConfig& config = {});

/// The same rows from one kd-tree query per point (k + 1 nearest, self skipped, cut at the
/// radius): for an infinite radius, where a grid has no cell size, and as the reference the grid
/// is benchmarked against. Only `neighbors` and `k` are filled.
NeighborTable KNearestWithinRadiusKdTree(const PointCloud& cloud, std::size_t k, float radius);

}  // namespace facet::search
