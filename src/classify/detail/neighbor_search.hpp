#pragma once
// The exact neighbour search of the scale selection (eq. 18/20): the k nearest points of a query,
// optionally bounded by a radius, in one total order (squared distance, then cloud index), so a
// result does not depend on the tree's shape or on k: the k nearest are always a prefix of the
// k + 1 nearest, ties included (Oakland's coordinates are in whole centimetres, so equal distances
// are common).
//
// The tree is nanoflann's (KDTreeSingleIndexAdaptor over the valid points, as search::KdTree);
// only the result set is ours. A neighbour is one 64-bit key, (float bits of the squared
// distance) · 2³² + cloud index: for non-negative floats the bits order as the values, so keys
// sort and compare as integers. Candidates are gathered in a buffer of up to 2 k and cut to the k
// nearest by nth_element when it fills (amortised O(1) per candidate, not the O(k) insertion of
// nanoflann's sorted KNNResultSet). Squared distances are nanoflann's L2_Simple_Adaptor ones,
// ((dx² + dy²) + dz²) with d = query − point.
#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <memory>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::classify::detail {

using NeighborKey = std::uint64_t;
inline std::uint32_t KeyIndex(NeighborKey key) { return static_cast<std::uint32_t>(key); }
inline float KeySquared(NeighborKey key) {
  return std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32));
}
/// The largest key with squared distance `squared` (>= 0): keys <= it are within that distance.
inline NeighborKey KeyBound(float squared) {
  return (static_cast<NeighborKey>(std::bit_cast<std::uint32_t>(squared)) << 32) | 0xffffffffu;
}

class NeighborSearch {
 public:
  /// Indexes the valid points of `cloud`; throws std::invalid_argument for more than 2^32 − 1
  /// points. An empty index answers every query with nothing.
  explicit NeighborSearch(const PointCloud& cloud);
  ~NeighborSearch();
  NeighborSearch(const NeighborSearch&) = delete;
  NeighborSearch& operator=(const NeighborSearch&) = delete;

  std::size_t size() const;
  /// Cloud indices of the indexed points in the tree's leaf order (spatially coherent).
  std::vector<std::uint32_t> LeafOrder() const;

  /// The min(k, size()) nearest points with squared distance <= max_squared [m²], ascending
  /// keys, into `out` (cleared first; its storage is reused). A NaN query, a NaN or negative
  /// bound or k = 0 give nothing.
  void Nearest(const Eigen::Vector3f& query, std::size_t k, float max_squared,
               std::vector<NeighborKey>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facet::classify::detail
