// The dense-query searches of the exact scale selection and the queries' leaf order
// (detail/first_neighbors.hpp).
#include "detail/first_neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace facet::classify::detail {

std::optional<search::RadiusGrid> BuildGatherGrid(const PointCloud& cloud,
                                                  const detail::NeighborSearch& index,
                                                  const std::vector<std::size_t>& queries,
                                                  const std::vector<std::size_t>& order,
                                                  const ScaleSelectionConfig& c) {
  const std::size_t k = c.k0;
  if (index.size() <= k || 2 * queries.size() < index.size()) return std::nullopt;
  if (cloud.size() >= std::numeric_limits<std::uint32_t>::max())
    return std::nullopt;  // beyond the grid's indices
  std::vector<float> kth;
  std::vector<detail::NeighborKey> nn;
  const std::size_t stride = std::max<std::size_t>(1, order.size() / kGridRadiusSample);
  for (std::size_t t = stride / 2; t < order.size(); t += stride) {
    const std::size_t q = queries[order[t]];
    if (!cloud.IsValid(q)) continue;
    index.Nearest(cloud.points[q], k + 1, std::numeric_limits<float>::infinity(), nn);
    if (nn.size() == k + 1) kth.push_back(detail::KeySquared(nn.back()));
  }
  if (kth.empty()) return std::nullopt;
  const auto at =
      kth.begin() + static_cast<std::ptrdiff_t>(kGridRadiusQuantile * static_cast<double>(kth.size() - 1));
  std::nth_element(kth.begin(), at, kth.end());
  const double cell = kGridCellPerRadius * std::sqrt(static_cast<double>(*at));
  if (!(cell > 0.0) || !std::isfinite(cell)) return std::nullopt;  // duplicates everywhere: the tree
  return std::optional<search::RadiusGrid>(std::in_place, cloud, cell);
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
