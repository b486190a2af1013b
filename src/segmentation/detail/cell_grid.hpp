#pragma once
// Cell-level planarity pre-pass for organized clouds (after CAPE / PEAC): the range image is cut
// into s×s cells (s <= 8). A cell is "flat" when at least half of its pixels are inliers: valid,
// within γ of the cell's plane, δ-connected to an earlier inlier (raster order, so the inliers
// form one δ-connected set), with inlier MSE < ε. The grower adds the inliers of a flat cell in
// one step when an exact sufficient condition shows that each of them passes seed 000's tests;
// the other pixels of the cell are handled point by point.
#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "facet/core/plane_accumulator.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::detail {

struct GrowRule;

struct Cell {
  PlaneAccumulator moments;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double max_residual = 0.0;  ///< [m] max |distance| of a point to the cell's own plane
  double radius = 0.0;        ///< [m] max distance of a point to the centroid
  double min_range = 0.0;     ///< [m] nearest point to the sensor
  double sigma_sq_sum = 0.0;  ///< Σ σ²(r) ≈ N σ²(r(centroid)) (noise-aware ε)
  double mse = 0.0;
  std::uint64_t inliers = 0;  ///< bit (v − v0)·s + (u − u0) set for an inlier pixel
};

class CellGrid {
 public:
  CellGrid() = default;
  /// Builds the grid of cells of `size`×`size` pixels (partial cells at the right / bottom).
  CellGrid(const PointCloud& cloud, std::uint32_t size, const GrowRule& rule);

  bool enabled() const { return size_ > 0; }
  std::uint32_t size() const { return size_; }
  std::uint32_t width() const { return width_; }
  std::uint32_t CellOf(std::uint32_t pixel) const {
    return ((pixel / width_) / size_) * cols_ + (pixel % width_) / size_;
  }
  std::size_t count() const { return flat_.size(); }
  bool Flat(std::uint32_t c) const { return flat_[c] != 0; }
  const Cell& Get(std::uint32_t c) const { return cells_[c]; }
  /// Flat cells, lowest MSE first (the seeds of seed order kFlattestFirst).
  const std::vector<std::uint32_t>& FlatOrder() const { return flat_order_; }
  /// The first inlier pixel of a flat cell (raster order).
  std::uint32_t FirstInlier(std::uint32_t c) const {
    const auto bit = static_cast<std::uint32_t>(std::countr_zero(cells_[c].inliers));
    return ((c / cols_) * size_ + bit / size_) * width_ + (c % cols_) * size_ + bit % size_;
  }
  /// Calls f(pixel, bit) for each pixel of cell c, row by row.
  template <class F>
  void ForEachPixel(std::uint32_t c, F&& f) const {
    const std::uint32_t u0 = (c % cols_) * size_, v0 = (c / cols_) * size_;
    const std::uint32_t u1 = std::min(u0 + size_, width_), v1 = std::min(v0 + size_, height_);
    for (std::uint32_t v = v0; v < v1; ++v)
      for (std::uint32_t u = u0; u < u1; ++u) f(v * width_ + u, (v - v0) * size_ + (u - u0));
  }
  /// Pixels of cell c (smaller at the right / bottom image border).
  std::size_t CellArea(std::uint32_t c) const {
    const std::uint32_t u0 = (c % cols_) * size_, v0 = (c / cols_) * size_;
    return static_cast<std::size_t>(std::min(u0 + size_, width_) - u0) * (std::min(v0 + size_, height_) - v0);
  }
  bool IsInlier(std::uint32_t c, std::uint32_t bit) const { return (cells_[c].inliers >> bit) & 1u; }
  /// Bit of a pixel inside its cell.
  std::uint32_t BitOf(std::uint32_t pixel) const {
    return ((pixel / width_) % size_) * size_ + (pixel % width_) % size_;
  }
  static constexpr std::uint32_t kNoCell = 0xFFFFFFFFu;
  /// The cell across side s (0 left, 1 right, 2 up, 3 down), or kNoCell at the image border.
  std::uint32_t Across(std::uint32_t c, int side) const {
    const std::uint32_t cu = c % cols_, cv = c / cols_;
    switch (side) {
      case 0:
        return cu > 0 ? c - 1 : kNoCell;
      case 1:
        return cu + 1 < cols_ ? c + 1 : kNoCell;
      case 2:
        return cv > 0 ? c - cols_ : kNoCell;
      default:
        return cv + 1 < rows_ ? c + cols_ : kNoCell;
    }
  }
  /// Calls f(a, b, a_bit, b_inlier) for each pixel a of cell c on side s and its 4-neighbour b
  /// across that side (in cell c2 = Across(c, s)): a's bit in c, whether b is an inlier of c2.
  template <class F>
  void ForEachSidePair(std::uint32_t c, int side, F&& f) const {
    const std::uint32_t c2 = Across(c, side);
    const std::uint32_t u0 = (c % cols_) * size_, v0 = (c / cols_) * size_;
    const std::uint32_t u1 = std::min(u0 + size_, width_), v1 = std::min(v0 + size_, height_);
    if (side <= 1) {
      const std::uint32_t u = side == 0 ? u0 : u1 - 1;
      const std::uint32_t ub = side == 0 ? u0 - 1 : u1;
      const std::uint32_t ub0 = (ub / size_) * size_;
      for (std::uint32_t v = v0; v < v1; ++v)
        f(v * width_ + u, v * width_ + ub, (v - v0) * size_ + (u - u0),
          IsInlier(c2, (v - v0) * size_ + (ub - ub0)));
    } else {
      const std::uint32_t v = side == 2 ? v0 : v1 - 1;
      const std::uint32_t vb = side == 2 ? v0 - 1 : v1;
      const std::uint32_t vb0 = (vb / size_) * size_;
      for (std::uint32_t u = u0; u < u1; ++u)
        f(v * width_ + u, vb * width_ + u, (v - v0) * size_ + (u - u0),
          IsInlier(c2, (vb - vb0) * size_ + (u - u0)));
    }
  }
  /// Calls f(q) for each 8-neighbour q of `pixel` in the image.
  template <class F>
  void ForEachImageNeighbor(std::uint32_t pixel, F&& f) const {
    const std::uint32_t u = pixel % width_, v = pixel / width_;
    for (int dv = -1; dv <= 1; ++dv) {
      if ((dv < 0 && v == 0) || (dv > 0 && v + 1 >= height_)) continue;
      for (int du = -1; du <= 1; ++du) {
        if ((du == 0 && dv == 0) || (du < 0 && u == 0) || (du > 0 && u + 1 >= width_)) continue;
        f(static_cast<std::uint32_t>(static_cast<std::int64_t>(pixel) +
                                     dv * static_cast<std::int64_t>(width_) + du));
      }
    }
  }
  /// Calls f(pixel) for the pixels on the border of cell c.
  template <class F>
  void ForEachBorderPixel(std::uint32_t c, F&& f) const {
    const std::uint32_t u0 = (c % cols_) * size_, v0 = (c / cols_) * size_;
    const std::uint32_t u1 = std::min(u0 + size_, width_), v1 = std::min(v0 + size_, height_);
    for (std::uint32_t v = v0; v < v1; ++v) {
      if (v == v0 || v + 1 == v1) {
        for (std::uint32_t u = u0; u < u1; ++u) f(v * width_ + u);
      } else {
        f(v * width_ + u0);
        if (u1 - 1 > u0) f(v * width_ + u1 - 1);
      }
    }
  }

 private:
  std::uint32_t size_ = 0, width_ = 0, height_ = 0, cols_ = 0, rows_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::uint8_t> flat_;
  std::vector<std::uint32_t> flat_order_;
};

}  // namespace facet::detail
