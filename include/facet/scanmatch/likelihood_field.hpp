#pragma once
/// \file The likelihood field of seed 001 fig. 1b: a grid built from earlier scans whose value
/// is 1 at occupied cells and at occluded cells (behind every obstacle, never seen free), and in
/// free space falls linearly with the distance to the nearest such cell (seed 001 §2.1: "the
/// log-likelihood decreasing in proportion to the distance to the nearest detected obstacle"),
/// reaching 0 at max_distance_m. Distances come from an exact Euclidean distance transform
/// (two 1D lower-envelope passes), computed once, so that a lookup is a bilinear interpolation
/// of four cells: continuous, with an analytic gradient. Outside the grid the value is
/// outside_value (1 by default: unknown space, like occluded space, does not pull) and the
/// gradient 0.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

namespace facet::scanmatch {

struct LikelihoodFieldConfig {
  double resolution_m = 0.1;     ///< [m], (0, 10], cell size (seed 001: 10 cm)
  double max_distance_m = 0.2;   ///< [m], > 0, distance at which the value reaches 0
  double margin_m = 1.0;         ///< [m], >= 0, grid border around the points and origins
  bool occluded_high = false;    ///< occluded / never-seen cells count as obstacles (value 1)
  /// [-], [0, 1], the value outside the grid. 1 suits a local map (points beyond it cost nothing);
  /// a submap for loop closure uses 0, so that sliding points off the submap gains nothing.
  double outside_value = 1.0;
  std::size_t max_cells = std::size_t{1} << 24;  ///< [-], > 0, larger grids are refused (status)
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const LikelihoodFieldConfig& config);

/// One earlier scan in the world frame: its laser origin and its returns.
struct WorldScan {
  Eigen::Vector2d origin_world = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> points_world;
};

enum class FieldStatus { kOk, kNoPoints, kTooLarge };

class LikelihoodField {
 public:
  LikelihoodField() = default;
  /// Builds the field of `scans`. A field without points or above max_cells has status
  /// kNoPoints / kTooLarge and evaluates to outside_value everywhere.
  LikelihoodField(const std::vector<WorldScan>& scans, const LikelihoodFieldConfig& config);

  FieldStatus status() const { return status_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return resolution_; }
  double max_distance_m() const { return max_distance_; }
  Eigen::Vector2d origin_world() const { return origin_; }  ///< corner of cell (0, 0)
  /// Value of cell (ix, iy) at the cell centre, in [0, 1]; outside_value outside.
  double Cell(int ix, int iy) const;
  /// Bilinear value at p; writes ∂value/∂p when gradient != nullptr.
  double Value(const Eigen::Vector2d& p_world, Eigen::Vector2d* gradient = nullptr) const;
  /// The same value and gradient at (x, y) without temporaries (the matcher's inner loop).
  double ValueAndGradient(double x_world, double y_world, double& dx, double& dy) const;

 private:
  FieldStatus status_ = FieldStatus::kNoPoints;
  int width_ = 0, height_ = 0;
  double resolution_ = 0.1;
  double inv_resolution_ = 10.0;
  double max_distance_ = 0.2;
  double outside_ = 1.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<float> cells_;  // row-major, y rows
};

inline double LikelihoodField::ValueAndGradient(double x_world, double y_world, double& dx, double& dy) const {
  const double u = (x_world - origin_.x()) * inv_resolution_ - 0.5;
  const double v = (y_world - origin_.y()) * inv_resolution_ - 0.5;
  dx = dy = 0.0;
  if (!(u >= -1.0 && v >= -1.0 && u <= width_ && v <= height_) || status_ != FieldStatus::kOk) return outside_;
  const int ix = int(std::floor(u)), iy = int(std::floor(v));
  const double fx = u - ix, fy = v - iy;
  double c00, c10, c01, c11;
  if (ix >= 0 && iy >= 0 && ix + 1 < width_ && iy + 1 < height_) {  // inside: no per-corner checks
    const float* row = cells_.data() + std::size_t(iy) * std::size_t(width_) + std::size_t(ix);
    c00 = row[0];
    c10 = row[1];
    c01 = row[width_];
    c11 = row[width_ + 1];
  } else {
    c00 = Cell(ix, iy);
    c10 = Cell(ix + 1, iy);
    c01 = Cell(ix, iy + 1);
    c11 = Cell(ix + 1, iy + 1);
  }
  const double ax = c10 - c00, bx = c11 - c01;
  dx = ((1.0 - fy) * ax + fy * bx) * inv_resolution_;
  dy = ((1.0 - fx) * (c01 - c00) + fx * (c11 - c10)) * inv_resolution_;
  return (1.0 - fy) * (c00 + fx * ax) + fy * (c01 + fx * bx);
}

/// Coarse-to-fine fields: level k has resolution and max distance scaled by 2^k; levels[0] is
/// the finest.
struct FieldPyramid {
  std::vector<LikelihoodField> levels;
};
FieldPyramid BuildFieldPyramid(const std::vector<WorldScan>& scans, const LikelihoodFieldConfig& finest,
                               int levels);

/// Squared Euclidean distance transform of a binary grid (row-major, `obstacle` nonzero):
/// squared distance in cells from each cell to the nearest obstacle cell; a large value when
/// there is none. Exposed for tests (brute-force oracle).
std::vector<double> SquaredDistanceTransform(const std::vector<unsigned char>& obstacle, int width, int height);

}  // namespace facet::scanmatch
