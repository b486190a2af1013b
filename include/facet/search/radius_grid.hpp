#pragma once
/// \file All points within a radius of a query, from the sorted voxel grid of neighbor_table.hpp
/// kept for repeated queries: the cells of side h within ceil(radius / h) of the query's cell,
/// row by row (a row of cells is one key range, found by binary search). Exact: the same set as a
/// brute-force scan. A radius that would need more rows than the caller allows is refused (the
/// caller searches elsewhere, e.g. a kd-tree), so a large radius never scans the whole cloud.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::search {

class RadiusGrid {
 public:
  /// The valid points of `cloud` in cells of side `cell_m` [m] (finite, > 0; raised where the
  /// cloud's extent would need more than 2^20 cells per axis). Throws std::invalid_argument for a
  /// bad cell size or a cloud of 2^32-1 points or more. The grid copies the coordinates (the cloud
  /// need not outlive it). Memory O(points). Const queries may run from several threads.
  RadiusGrid(const PointCloud& cloud, double cell_m);
  ~RadiusGrid();
  RadiusGrid(RadiusGrid&&) noexcept;
  RadiusGrid& operator=(RadiusGrid&&) noexcept;

  std::size_t size() const;  ///< indexed (valid) points
  double cell_size_m() const;

  /// Appends to `keys` one key per indexed point p with squared distance d² <= max_squared [m²]
  /// to `query`, d² = ((dx² + dy²) + dz²) in float with d = query − p (nanoflann's
  /// L2_Simple_Adaptor, so the same bits as its searches); key = (float bits of d²) · 2³² + cloud
  /// index, in no particular order. Returns false, and appends nothing, when the rows of cells the
  /// radius needs (the (y, z) square of cells within the radius) are more than `max_rows` or more
  /// than 256, or for a NaN query, a NaN, negative or infinite bound or max_rows = 0.
  bool Within(const Eigen::Vector3f& query, float max_squared, std::size_t max_rows,
              std::vector<std::uint64_t>& keys) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facet::search
