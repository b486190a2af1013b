#pragma once
// The first neighbourhoods of the exact scale selection from one grid search (search::
// KNearestWithinRadius), the grid for its gathers within r*, and the queries' leaf order
// (scale_selection.cpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "facet/classify/scale_selection.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/search/neighbor_table.hpp"
#include "facet/search/radius_grid.hpp"
#include "neighbor_search.hpp"

namespace facet::classify::detail {

/// The nearest other points of every point (up to kTableRow) within a radius, from one grid search
/// (search::KNearestWithinRadius): the first neighbourhood of each query and, while they reach,
/// its larger sizes and counts within r*. A query with fewer than k0 in its row is searched in the
/// tree instead. The rows' order is the tree search's key order ((squared distance bits, cloud
/// index)), so results are the same with or without the table.
struct FirstNeighbors {
  search::NeighborTable table;  ///< empty: no table, every search in the tree
  /// The gathers within r* (Neighborhood::CountWithin) that need few rows of its cells; empty: the tree
  std::optional<search::RadiusGrid> grid;
  std::size_t min_row = 0;      ///< rows shorter than this (k0) are not used
  /// [m²] a row that is not full holds every point with a squared distance <= this
  float complete_squared = -1.0f;
  struct Row {
    const std::uint32_t* indices = nullptr;  ///< nullptr: not usable
    std::size_t size = 0;
    float complete_squared = -1.0f;  ///< see Neighborhood::ResetFromRow
  };
  Row RowOf(std::size_t i) const {
    if (table.k == 0) return {};
    const std::uint32_t* row = table.neighbors.data() + i * table.k;
    if (row[table.k - 1] != search::kNoNeighbor) return {row, table.k, -1.0f};
    const auto size = static_cast<std::size_t>(std::find(row, row + table.k, search::kNoNeighbor) - row);
    if (size < min_row) return {};
    return {row, size, complete_squared};
  }
};

/// [points] other points per table row at most (search::NeighborTableConfig allows 64): rows serve
/// the first k0 + 1 and the sizes and counts within r* they reach. (Speed only; measured on Oakland
/// in docs/classification.md, round 7: 31 cost fewer instructions than 15 and 63.)
inline constexpr std::size_t kTableRow = 31;

/// [-] quantile of the sampled k0-th neighbour distances taken as the table's radius: rows of
/// points farther apart fall back to the tree. (Speed only: the results do not depend on it.)
inline constexpr double kTableRadiusQuantile = 0.5;
/// [queries] sampled for that quantile (evenly strided over the queries' leaf order).
inline constexpr std::size_t kTableRadiusSample = 1024;

/// [-] the cell side of the grid for the gathers within r* (search::RadiusGrid), in table cells
/// (the table's side is chosen for ~12 points per cell at its radius; gathers reach ~4× as many
/// points). Speed only: measured on Oakland in docs/classification.md, round 8 (1, 1.5, 2, 2.5, 3:
/// 2 cost the fewest instructions).
inline constexpr double kGatherCellPerTableCell = 2.0;
/// [rows] of grid cells a gather may scan (a 6×6 square of rows, each a key range); gathers that
/// need more (sparse places, r* far beyond the density) go to the tree, which prunes a capped
/// gather better than a cube of cells. Speed only (round 8: 9–100 measured, 25–49 within 0.3 %).
inline constexpr std::size_t kGatherRows = 36;

/// The table for the first searches, or none where it cannot pay: it searches every valid point
/// of the cloud, so it is built only when at least half of them are queried, and only for k0 <=
/// kTableRow and k0 < k_threshold. Its radius is a density estimate: the median distance to the k0-th
/// nearest other point over a strided sample of the queries (tree searches).
FirstNeighbors BuildFirstNeighbors(const PointCloud& cloud, const detail::NeighborSearch& index,
                                   const std::vector<std::size_t>& queries,
                                   const std::vector<std::size_t>& order, const ScaleSelectionConfig& c);

/// Positions into `queries`, sorted (stably) by the leaf rank of their point; points outside the
/// index (invalid) last. A counting sort: O(cloud size + queries).
std::vector<std::size_t> LeafOrder(const detail::NeighborSearch& index, std::size_t cloud_size,
                                   const std::vector<std::size_t>& queries);

}  // namespace facet::classify::detail
