#pragma once
// Moments (count, sum, sum of outer products) of the points in each occupied cell of a uniform
// grid, in flat arrays sorted by cell (x, then y, then z), and the moments of the block of B³
// cells nearest to a position (a cube of side B cells whose centre is within half a cell of the
// position per axis). No node-based containers: one sort per level, run-length sums.
#include <Eigen/Core>
#include <array>
#include <cstddef>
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

/// Cell indices per axis are packed into 21 bits each: x << 42 | y << 21 | z (all >= 0, the
/// points are relative to their lower corner).
inline constexpr int kCellBits = 21;
/// Largest cell index per axis the grids accept (room for a block of up to 8 cells above it).
inline constexpr double kMaxCellIndex = static_cast<double>((1 << kCellBits) - 16);

/// Packed cell key of relative position q at cells of size 1 / inverse_cell (q >= 0, q · inverse_cell
/// < kMaxCellIndex: callers check the extent).
std::uint64_t PackedCell(const Eigen::Vector3d& q, double inverse_cell);

/// The occupied columns of one block: per row x of the block (ascending from `x0`), the range
/// [first, last) of column indices whose y lies in the block's y range. Blocks with the same
/// (x0, y0) have the same columns, so a caller may keep one and reuse it for other z.
struct BlockColumns {
  std::int64_t x0 = 0, y0 = 0;
  int rows = -1;  ///< rows found (< 0: none yet)
  std::uint32_t first[8] = {}, last[8] = {};
};

class MomentGrid {
 public:
  /// Cells of size `cell_m` over `points` (relative coordinates, all >= 0 and finite,
  /// q / cell_m < kMaxCellIndex).
  MomentGrid(const std::vector<Eigen::Vector3d>& points, double cell_m);
  /// The grid of twice the cell size, from this one's cells (same sums, fewer additions).
  MomentGrid Coarsened() const;

  double cell() const { return cell_; }
  std::size_t cells() const { return keys_.size(); }
  /// The packed lower corner of the block of `block`³ cells whose centre is nearest to q, offset
  /// by `block` per axis so that it stays >= 0: the block's identity (equal keys, equal blocks).
  std::uint64_t BlockKey(const Eigen::Vector3d& q, int block) const;
  /// Moments of the block of `block`³ cells whose centre is nearest to q (a cube of side
  /// block · cell centred within half a cell of q per axis).
  Moments BoxAround(const Eigen::Vector3d& q, int block) const;
  /// BoxAround in two steps: the block's lower corner (cells, >= −block per axis) ...
  std::array<std::int64_t, 3> BlockCorner(const Eigen::Vector3d& q, int block) const;
  /// ... its columns (a caller may keep them for other z of the same (x0, y0)) ...
  void FindColumns(std::int64_t x0, std::int64_t y0, int block, BlockColumns& columns) const;
  /// ... and the sum of their cells with z in [z0, z0 + block), in key order (BoxAround's sums).
  Moments SumColumns(const BlockColumns& columns, std::int64_t z0, int block) const;
  /// BlockKey of a corner from BlockCorner.
  static std::uint64_t BlockKeyOfCorner(const std::array<std::int64_t, 3>& lo, int block);

 private:
  explicit MomentGrid(double cell_m) : cell_(cell_m), inverse_cell_(1.0 / cell_m) {}
  /// Run-length sums of the points in key order into this grid's cells, and the indices.
  void Collect(const std::vector<std::uint64_t>& sorted_keys, const std::vector<std::uint32_t>& order,
               const std::vector<Eigen::Vector3d>& points);
  /// Builds row_begin_ from column_keys_ (or leaves it empty when the rows are too sparse).
  void IndexRows();
  double cell_;
  double inverse_cell_;
  std::vector<std::uint64_t> keys_;          ///< sorted, one per occupied cell
  std::vector<Moments> moments_;             ///< parallel to keys_
  std::vector<std::uint64_t> column_keys_;   ///< sorted (x, y) = key >> kCellBits, one per column
  std::vector<std::uint32_t> column_begin_;  ///< per column its first cell; one more at the end
  std::vector<std::uint32_t> row_begin_;     ///< per x its first column, one more at the end; empty: none
};

}  // namespace facet::classify::detail
