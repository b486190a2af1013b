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
///
/// Sub-cell field (`sub_cell`, opt-in): each occupied cell gets the segment fitted to the
/// returns of its 3×3 block of cells (through their mean along their principal direction, ±√3 σ
/// long; where the block's scatter is not flat, a corner or clutter, its returns count as
/// points), and each cell stores the line of the segment nearest to its centre (through the
/// segment's closest point, normal towards the centre). A lookup blends the four corners'
/// distances |n·p − o| (each capped at max_distance_m) bilinearly, so that next to a straight
/// wall the distance is the point-to-line distance and the field peaks on the wall itself, not
/// at the centre of the occupied cell (the cell-centre field biases matches by up to half a cell).
#include <Eigen/Core>
#include <algorithm>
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
  /// Sub-cell distances (segment lines per cell, see above); false: distances between cell
  /// centres (the seed's grid field). Ignored with occluded_high (occluded cells have no line).
  /// Off by default: it removes the grid's bias in simulation (5 cm → 2 mm from the true pose),
  /// but on the real logs it was mixed (docs/scanmatch.md), 1.5× the match's instructions, and the
  /// simulated corridor without odometry drifts past the CLI test's 0.2 m ATE with it.
  bool sub_cell = false;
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
  double ValueAndGradient(double x_world, double y_world, double& dx, double& dy) const {
    return sub_cell() ? Lookup<true>(x_world, y_world, dx, dy) : Lookup<false>(x_world, y_world, dx, dy);
  }
  /// Whether this field was built with sub-cell lines (LikelihoodFieldConfig::sub_cell).
  bool sub_cell() const { return !lines_.empty(); }
  /// ValueAndGradient for a field whose sub_cell() is kSubCell (the matcher picks it once per
  /// level, so that the lookup inlines into its loop).
  template <bool kSubCell>
  [[gnu::always_inline]] double Lookup(double x_world, double y_world, double& dx, double& dy) const;

 private:
  FieldStatus status_ = FieldStatus::kNoPoints;
  int width_ = 0, height_ = 0;
  double resolution_ = 0.1;
  double inv_resolution_ = 10.0;
  double max_distance_ = 0.2;
  double inv_max_distance_ = 5.0;
  double outside_ = 1.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  /// A cell's line in grid-local metres (p − origin_): distance |nx·x + ny·y − o|; n = 0 and
  /// o = −d gives the constant d (no return within reach: d = max_distance_m).
  struct Line {
    float nx = 0.0f, ny = 0.0f, o = 0.0f;
  };
  Line LineOf(int ix, int iy) const;
  void BuildSubCell(const std::vector<WorldScan>& scans);
  double LineReach() const { return max_distance_ + std::sqrt(2.0) * resolution_; }
  void StampSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, std::vector<double>& best);
  [[gnu::always_inline]] double SubCellValueAndGradient(double lx, double ly, int ix, int iy, double fx, double fy,
                                                         double& dx, double& dy) const;
  std::vector<float> cells_;  // row-major, y rows
  std::vector<Line> lines_;   // sub-cell field only, same layout
};

template <bool kSubCell>
inline double LikelihoodField::Lookup(double x_world, double y_world, double& dx, double& dy) const {
  const double u = (x_world - origin_.x()) * inv_resolution_ - 0.5;
  const double v = (y_world - origin_.y()) * inv_resolution_ - 0.5;
  dx = dy = 0.0;
  if (!(u >= -1.0 && v >= -1.0 && u <= width_ && v <= height_) || status_ != FieldStatus::kOk) return outside_;
  const int ix = int(std::floor(u)), iy = int(std::floor(v));
  const double fx = u - ix, fy = v - iy;
  if constexpr (kSubCell) return SubCellValueAndGradient(x_world - origin_.x(), y_world - origin_.y(), ix, iy, fx, fy, dx, dy);
  double c00 = 0, c10 = 0, c01 = 0, c11 = 0;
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

inline double LikelihoodField::SubCellValueAndGradient(double lx, double ly, int ix, int iy, double fx, double fy,
                                                       double& dx, double& dy) const {
  Line l[4];
  if (ix >= 0 && iy >= 0 && ix + 1 < width_ && iy + 1 < height_) {
    const Line* row = lines_.data() + std::size_t(iy) * std::size_t(width_) + std::size_t(ix);
    l[0] = row[0];
    l[1] = row[1];
    l[2] = row[width_];
    l[3] = row[width_ + 1];
  } else {
    l[0] = LineOf(ix, iy);
    l[1] = LineOf(ix + 1, iy);
    l[2] = LineOf(ix, iy + 1);
    l[3] = LineOf(ix + 1, iy + 1);
  }
  // Corner k's capped distance m[k] and its gradient sign·n (zero beyond the cap); four lanes at
  // once and branch-free (which side of a line a point lies on is a coin flip next to the wall).
  // Bilinear weights (1 − fx)(1 − fy), fx(1 − fy), (1 − fx)fy, fx·fy.
  const Eigen::Array4d nx(l[0].nx, l[1].nx, l[2].nx, l[3].nx), ny(l[0].ny, l[1].ny, l[2].ny, l[3].ny);
  const Eigen::Array4d o(l[0].o, l[1].o, l[2].o, l[3].o);
  const Eigen::Array4d sd = nx * lx + ny * ly - o;
  const Eigen::Array4d a = sd.abs();
  const Eigen::Array4d m = a.min(max_distance_);
  const Eigen::Array4d sign = (a < max_distance_).select((sd < 0.0).select(-1.0, Eigen::Array4d::Ones()), 0.0);
  const Eigen::Array4d w((1.0 - fx) * (1.0 - fy), fx * (1.0 - fy), (1.0 - fx) * fy, fx * fy);
  const Eigen::Array4d ws = w * sign;
  const double d = (w * m).sum();
  const double ddx = ((1.0 - fy) * (m[1] - m[0]) + fy * (m[3] - m[2])) * inv_resolution_ + (ws * nx).sum();
  const double ddy = ((1.0 - fx) * (m[2] - m[0]) + fx * (m[3] - m[1])) * inv_resolution_ + (ws * ny).sum();
  dx = -ddx * inv_max_distance_;
  dy = -ddy * inv_max_distance_;
  return 1.0 - d * inv_max_distance_;
}

/// Coarse-to-fine fields: level k has resolution and max distance scaled by 2^k; levels[0] is
/// the finest and the only one built with `finest.sub_cell` (the coarser levels only have to
/// bring the match within reach of the next finer one; they use the cell-centre field).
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
