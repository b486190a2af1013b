#pragma once
// A kd-tree over the valid points of a cloud for the exact scale selection (eq. 18/20): the k
// nearest points of a query, optionally bounded by a radius, in one total order (squared distance,
// then cloud index), so a result does not depend on the tree's shape or on k: the k nearest are
// always a prefix of the k + 1 nearest, ties included (Oakland's coordinates are in whole
// centimetres, so equal distances are common).
//
// A neighbour is one 64-bit key, (float bits of the squared distance) · 2³² + cloud index: for
// non-negative floats the bits order as the values, so keys sort and compare as integers. Points
// are stored in leaf order (a node's points are contiguous), 16 bytes each, so a query reads a
// few contiguous runs; the leaf order is also a spatially coherent order for the queries.
// Candidates are gathered in a buffer of up to 2 k and cut to the k nearest by nth_element when
// it fills (amortised O(1) per candidate, not the O(k) insertion of a sorted result list).
// Squared distances are float, ((dx² + dy²) + dz²) with d = query − point, as nanoflann's
// L2_Simple_Adaptor (search::KdTree) computes them.
#include <Eigen/Core>
#include <bit>
#include <cstdint>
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

class PointIndex {
 public:
  /// Indexes the valid points of `cloud`; throws std::invalid_argument for more than 2^32 − 1
  /// points. An empty index answers every query with nothing.
  explicit PointIndex(const PointCloud& cloud);

  std::size_t size() const { return points_.size(); }
  /// Cloud indices of the indexed points in leaf order (spatially coherent).
  std::vector<std::uint32_t> LeafOrder() const;

  /// The min(k, size()) nearest points with squared distance <= max_squared [m²], ascending
  /// keys, into `out` (cleared first; its storage is reused). A NaN query, a NaN or negative
  /// bound or k = 0 give nothing.
  void Nearest(const Eigen::Vector3f& query, std::size_t k, float max_squared,
               std::vector<NeighborKey>& out) const;

 private:
  struct Point {
    float c[3];           ///< x, y, z [m]
    std::uint32_t index;  ///< in the cloud
  };
  struct Node {
    float lo[3], hi[3];                ///< bounds of the node's points
    std::uint32_t begin = 0, end = 0;  ///< its points: points_[begin, end)
    std::uint32_t child = 0;  ///< first of two children (nodes_[child], nodes_[child + 1]); 0: a leaf
  };
  void Build(std::size_t node, std::uint32_t begin, std::uint32_t end);
  std::vector<Point> points_;
  std::vector<Node> nodes_;
};

}  // namespace facet::classify::detail
