#pragma once
// The searches of the exact scale selection where the queries are dense (scale_selection.cpp): the
// grid for the searches with a finite bound, the batches of queries that share one candidate gather
// (one tree leaf each, detail::QueryBatch), and the queries' leaf order.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "facet/classify/scale_selection.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/search/radius_grid.hpp"
#include "neighbor_search.hpp"

namespace facet::classify::detail {

/// [-] quantile of the sampled k0-th neighbour distances that sets the grid's cell: a density
/// estimate. (Speed only: the results do not depend on it.)
inline constexpr double kGridRadiusQuantile = 0.5;
/// [queries] sampled for that quantile (evenly strided over the queries' leaf order).
inline constexpr std::size_t kGridRadiusSample = 1024;

/// [-] the cell side of the grid for the bounded searches (search::RadiusGrid), in sampled k0-th
/// distances. Speed only: measured on Oakland in docs/classification.md, round 10 (1 and 2; 2 cost
/// fewer instructions; rounds 8–9 used 2 × the first-neighbour table's cell, which is ≈ that radius).
inline constexpr double kGridCellPerRadius = 2.0;
/// [rows] of grid cells a gather may scan (a 6×6 square of rows, each a key range); gathers that
/// need more (sparse places, r* far beyond the density) go to the tree, which prunes a capped
/// gather better than a cube of cells. Speed only (round 8: 9–100 measured, 25–49 within 0.3 %).
inline constexpr std::size_t kGatherRows = 36;

/// The dense-query searches, or none where they cannot pay: the grid indexes every valid point of
/// the cloud, so it is built only when at least half of them are queried. Its cell comes from a
/// density estimate: the median distance to the k0-th nearest other point over a strided sample of
/// the queries (tree searches).
std::optional<search::RadiusGrid> BuildGatherGrid(const PointCloud& cloud,
                                                  const detail::NeighborSearch& index,
                                                  const std::vector<std::size_t>& queries,
                                                  const std::vector<std::size_t>& order,
                                                  const ScaleSelectionConfig& c);

/// Positions into `queries`, sorted (stably) by the leaf rank of their point; points outside the
/// index (invalid) last. A counting sort: O(cloud size + queries).
std::vector<std::size_t> LeafOrder(const detail::NeighborSearch& index, std::size_t cloud_size,
                                   const std::vector<std::size_t>& queries);

}  // namespace facet::classify::detail
