// The first neighbourhoods of the exact scale selection and the queries' leaf order
// (detail/first_neighbors.hpp).
#include "detail/first_neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace facet::classify::detail {

FirstNeighbors BuildFirstNeighbors(const PointCloud& cloud, const detail::NeighborSearch& index,
                                   const std::vector<std::size_t>& queries,
                                   const std::vector<std::size_t>& order, const ScaleSelectionConfig& c) {
  FirstNeighbors first;
  const std::size_t k = c.k0;
  // Row + self never more than the neighbourhood's cap (k_threshold, the indexed points).
  const std::size_t row = std::min<std::size_t>({kTableRow, c.k_threshold - 1, index.size() - 1});
  if (index.size() <= k || row < k || 2 * queries.size() < index.size()) return first;
  if (cloud.size() >= std::numeric_limits<std::uint32_t>::max()) return first;  // beyond the table's indices
  std::vector<float> kth;
  std::vector<detail::NeighborKey> nn;
  const std::size_t stride = std::max<std::size_t>(1, order.size() / kTableRadiusSample);
  for (std::size_t t = stride / 2; t < order.size(); t += stride) {
    const std::size_t q = queries[order[t]];
    if (!cloud.IsValid(q)) continue;
    index.Nearest(cloud.points[q], k + 1, std::numeric_limits<float>::infinity(), nn);
    if (nn.size() == k + 1) kth.push_back(detail::KeySquared(nn.back()));
  }
  if (kth.empty()) return first;
  const auto at =
      kth.begin() + static_cast<std::ptrdiff_t>(kTableRadiusQuantile * static_cast<double>(kth.size() - 1));
  std::nth_element(kth.begin(), at, kth.end());
  const float radius = std::sqrt(*at) * (1.0f + 1e-6f);          // rows hold the points strictly within it
  if (!(radius > 0.0f) || !std::isfinite(radius)) return first;  // duplicates everywhere: the tree
  search::NeighborTableConfig table_config;
  table_config.k = row;
  table_config.radius_m = radius;
  first.table = search::KNearestWithinRadius(cloud, table_config);
  if (first.table.cell_size_m > 0.0f) first.grid.emplace(cloud, kGatherCellPerTableCell * first.table.cell_size_m);
  first.min_row = k;
  // The table keeps d² <= the largest float below radius² (strictly within the radius).
  first.complete_squared = std::nextafter(radius * radius, 0.0f);
  return first;
}

std::vector<std::size_t> LeafOrder(const detail::NeighborSearch& index, std::size_t cloud_size,
                                   const std::vector<std::size_t>& queries) {
  const std::vector<std::uint32_t> leaf = index.LeafOrder();
  std::vector<std::size_t> rank(cloud_size, leaf.size());
  for (std::size_t i = 0; i < leaf.size(); ++i) rank[leaf[i]] = i;
  std::vector<std::size_t> start(leaf.size() + 2, 0);
  for (std::size_t q : queries) ++start[rank[q] + 1];
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<std::size_t> order(queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q) order[start[rank[queries[q]]]++] = q;
  return order;
}

}  // namespace facet::classify::detail
