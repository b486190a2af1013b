#pragma once
/// \file A kd-tree over the valid points of a PointCloud: k nearest neighbours and radius search.
///
/// The tree copies the valid points (NaN points are skipped), so it does not depend on the
/// cloud's lifetime. Results name points by their index in the original cloud. An empty cloud (or
/// one without a valid point) gives an empty tree whose queries return nothing; this is not an
/// error. Queries are const and may run concurrently from several threads; building is not
/// thread-safe with respect to the same object.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::search {

/// One neighbour: index in the original cloud and squared Euclidean distance [m²].
struct Neighbor {
  std::uint32_t index = 0;
  float squared_distance = 0.0f;
};

struct KdTreeConfig {
  std::size_t leaf_size = 16;  ///< [points], >= 1: maximum points per leaf (speed trade-off only)
};
/// Throws std::invalid_argument naming the field.
void Validate(const KdTreeConfig& config);

class KdTree {
 public:
  explicit KdTree(const PointCloud& cloud, const KdTreeConfig& config = {});
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  /// Number of indexed (valid) points.
  std::size_t size() const;
  bool empty() const { return size() == 0; }

  /// The min(k, size()) nearest points, nearest first. A query point that is itself in the cloud
  /// is returned as its own nearest neighbour (distance 0).
  std::vector<Neighbor> Nearest(const Eigen::Vector3f& query, std::size_t k) const;
  /// Same, into `out` (cleared first) so callers can reuse its storage.
  void Nearest(const Eigen::Vector3f& query, std::size_t k, std::vector<Neighbor>& out) const;
  /// The nearest point when its squared distance is <= max_squared_distance [m²]: true and `out`
  /// set (the same point Nearest(query, 1) returns), else false. Exact; branches beyond the bound
  /// are not visited, so a bounded query (ICP's distance limit) visits fewer leaves.
  bool NearestWithin(const Eigen::Vector3f& query, float max_squared_distance, Neighbor& out) const;

  /// Every point with distance <= radius [m], nearest first. Negative or NaN radius: nothing.
  std::vector<Neighbor> Radius(const Eigen::Vector3f& query, float radius) const;
  void Radius(const Eigen::Vector3f& query, float radius, std::vector<Neighbor>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facet::search
