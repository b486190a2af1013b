#pragma once
// Moments (count, sum, sum of outer products) of the points in each cell of a uniform grid, in a
// hash map (open addressing), and the moments of the box of 2×2×2 cells nearest to a position
// (a cube of half-width one cell whose centre is within half a cell of the position per axis).
#include <Eigen/Core>
#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <vector>

namespace facet::classify::detail {

/// Weighted moments of a point set, coordinates relative to the grid's origin.
struct Moments {
  double n = 0.0;                                      ///< (weighted) count
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();       ///< Σ w q
  Eigen::Matrix<double, 6, 1> sq = decltype(sq)::Zero();  ///< Σ w q qᵀ: xx xy xz yy yz zz
  void Add(const Eigen::Vector3d& q, double w = 1.0);
  void AddScaled(const Moments& m, double w);
  /// Population covariance [m²]; zero when empty.
  Eigen::Matrix3d Covariance() const;
  Eigen::Vector3d Mean() const { return sum / n; }
};

struct CellKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const CellKey&) const = default;
};

class MomentGrid {
 public:
  /// Cells of size `cell_m` over `points` (relative coordinates, all finite, |q| / cell_m < 2^30).
  MomentGrid(const std::vector<Eigen::Vector3d>& points, double cell_m);
  /// The grid of twice the cell size, from this one's cells (same sums, fewer additions).
  MomentGrid Coarsened() const;

  double cell() const { return cell_; }
  std::size_t cells() const { return keys_.size(); }
  CellKey KeyOf(const Eigen::Vector3d& q) const;
  /// The cell's moments, nullptr when empty.
  const Moments* Find(const CellKey& key) const;
  /// Dense index of an occupied cell (in [0, cells())); cells() when empty.
  std::size_t IndexOf(const CellKey& key) const;
  const Moments& At(std::size_t index) const { return moments_[index]; }
  /// Moments of the block of `block`³ cells whose centre is nearest to q (a cube of side
  /// block · cell centred within half a cell of q per axis).
  Moments BoxAround(const Eigen::Vector3d& q, int block) const;

 private:
  explicit MomentGrid(double cell_m) : cell_(cell_m), inverse_cell_(1.0 / cell_m) {}
  Moments& Insert(const CellKey& key);
  void Grow();
  /// Sorts the cells by (x, y, z) and indexes the columns (x, y), so that a block costs one
  /// lookup per column instead of one per cell.
  void Finish();
  double cell_;
  double inverse_cell_;
  std::vector<CellKey> keys_;     ///< dense, one per occupied cell
  std::vector<Moments> moments_;  ///< parallel to keys_
  std::vector<std::int32_t> slots_;  ///< index into keys_, −1 empty; size a power of two
  std::vector<std::int32_t> z_;       ///< per cell (sorted): its z, for the search within a column
  std::vector<std::uint32_t> column_begin_, column_end_;  ///< per column: its cells [begin, end)
  std::vector<CellKey> column_keys_;                       ///< per column: (x, y, 0)
  std::vector<std::int32_t> column_slots_;                 ///< index into column_keys_, −1 empty
};

}  // namespace facet::classify::detail
