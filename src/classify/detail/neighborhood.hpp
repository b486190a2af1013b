#pragma once
// The sorted nearest neighbours of one query point, fetched from the kd-tree on demand (never
// more than `cap`), with the moments of any prefix of them kept incrementally.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/search/kd_tree.hpp"

namespace facet::classify::detail {

class Neighborhood {
 public:
  Neighborhood(const PointCloud& cloud, const search::KdTree& tree, std::size_t cap)
      : cloud_(cloud), tree_(tree), cap_(std::min(cap, tree.size())) {}

  /// Starts over at a new query point with `initial` neighbours fetched.
  void Reset(const Eigen::Vector3f& query, std::size_t initial);
  /// Fetches at least min(k, cap) neighbours; returns how many are cached.
  std::size_t Ensure(std::size_t k);
  std::size_t cached() const { return nn_.size(); }
  std::size_t cap() const { return cap_; }
  /// Number of neighbours within `radius` [m] (at most cap), fetching more as needed.
  std::size_t CountWithin(double radius);
  /// Distance [m] to the k-th nearest (1-based, k <= cached()).
  double Distance(std::size_t k) const;
  /// Plane fit and mean neighbour distance [m] of the k nearest (k <= cached()).
  const PlaneAccumulator& Moments(std::size_t k);
  double MeanDistance() const { return count_ > 0 ? sum_distance_ / static_cast<double>(count_) : 0.0; }

 private:
  void Fetch(std::size_t k);
  const PointCloud& cloud_;
  const search::KdTree& tree_;
  std::size_t cap_;
  Eigen::Vector3f query_ = Eigen::Vector3f::Zero();
  std::vector<search::Neighbor> nn_;
  PlaneAccumulator moments_;
  std::size_t count_ = 0;  ///< prefix length held in moments_
  double sum_distance_ = 0.0;
};

}  // namespace facet::classify::detail
