#pragma once
// The sorted nearest neighbours of one query point, fetched from a NeighborSearch on demand (never
// more than `cap`), with the moments of every prefix of them (so any k costs O(1) once reached).
// Neighbours are ordered by (squared distance, cloud index; NeighborSearch's keys), so a larger fetch keeps
// the earlier ones as its prefix and the moments of a prefix depend only on its points, not on the fetches
// before.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/search/radius_grid.hpp"
#include "neighbor_search.hpp"

namespace facet::classify::detail {

class Neighborhood {
 public:
  Neighborhood(const PointCloud& cloud, const NeighborSearch& index, std::size_t cap)
      : cloud_(cloud), index_(index), cap_(std::min(cap, index.size())), prefix_(cap_ + 1) {}

  /// Starts over at a new query point with `initial` neighbours fetched. The previous query's
  /// result bounds the search (a hint for speed only: the result is the same in any order).
  void Reset(const Eigen::Vector3f& query, std::size_t initial);
  /// Starts over at cloud point `self` with its nearest neighbours taken from a row of
  /// search::KNearestWithinRadius: `others` (< cap) cloud indices, the nearest other points in
  /// (squared distance, index) order. With self they are the others + 1 nearest, the list
  /// Reset(point, others + 1) fetches (squared distances recomputed as the search's). A row that
  /// is not full holds every point strictly within the table's radius: pass that as
  /// `complete_squared` [m²] (every point with a squared distance <= it is in the row), else −1.
  void ResetFromRow(std::uint32_t self, const std::uint32_t* row, std::size_t others, float complete_squared);
  /// Searches with a finite bound (CountWithin's gathers within r*, Reset's search bounded by the
  /// previous query) from `grid` (not owned, indexing the same cloud; nullptr: the tree only) when
  /// they need at most `max_rows` rows of its cells, else from the tree. Speed only: the grid
  /// returns every point within the bound with the tree's keys, so the lists are the same.
  void UseGrid(const search::RadiusGrid* grid, std::size_t max_rows) { grid_ = grid, grid_rows_ = max_rows; }
  /// Fetches at least min(k, cap) neighbours when there are that many; returns how many are cached.
  std::size_t Ensure(std::size_t k);
  std::size_t cached() const { return nn_.size(); }
  std::size_t cap() const { return cap_; }
  /// Number of neighbours within `radius` [m] (at most cap), fetching more as needed: only those
  /// within `radius`, so a large radius costs at most cap neighbours.
  std::size_t CountWithin(double radius);
  /// Distance [m] to the k-th nearest (1-based, k <= cached()).
  double Distance(std::size_t k) const;
  /// The sums of one prefix about the query q: Σ q, Σ q qᵀ (upper triangle: xx xy xz yy yz zz),
  /// Σ distance.
  struct Prefix {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    double distance = 0;
  };
  /// The sums of the k nearest about the query (0 <= k <= cached()).
  const Prefix& Sums(std::size_t k);
  /// Moments of the k nearest about the query (1 <= k <= cached()), for PlaneAccumulator::Fit.
  PlaneAccumulator Moments(std::size_t k);

 private:
  /// The min(k, cap) nearest within `max_squared` [m²] (from the grid where it takes the bound).
  void Fetch(std::size_t k, float max_squared);
  /// Fetch(k, max_squared)'s list from the grid into nn_; false (nn_ cleared) where it has no grid
  /// or refuses the bound (infinite, or more rows than grid_rows_).
  bool FetchFromGrid(std::size_t k, float max_squared);
  const PointCloud& cloud_;
  const NeighborSearch& index_;
  std::size_t cap_;
  Eigen::Vector3f query_ = Eigen::Vector3f::Zero();
  std::vector<NeighborKey> nn_;  ///< ascending
  /// Every point within this squared distance [m²] is in nn_ (−1: only those nearer than the last).
  float complete_squared_ = -1.0f;
  std::vector<Prefix> prefix_;  ///< prefix_[i]: sums of the first i neighbours (prefix_[0] = 0), cap + 1
  std::size_t summed_ = 1;      ///< prefix_[0, summed_) are those of the current nn_
  std::size_t hint_k_ = 0;      ///< the last Reset found this many (0: no hint)
  Eigen::Vector3f hint_query_ = Eigen::Vector3f::Zero();
  double hint_distance_ = 0.0;  ///< [m] its hint_k_-th nearest
  const search::RadiusGrid* grid_ = nullptr;  ///< see UseGrid
  std::size_t grid_rows_ = 0;                 ///< [rows] a grid search may scan
};

}  // namespace facet::classify::detail
