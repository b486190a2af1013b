#include "detail/cell_grid.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "detail/region_grower.hpp"

namespace facet::detail {

namespace {

// Fills `cell` and returns whether it is flat under `rule` (see the file comment).
bool AnalyseCell(const PointCloud& cloud, const CellGrid& grid, std::uint32_t c, const GrowRule& rule,
                 Cell& cell) {
  const auto& pts = cloud.points;
  const std::uint32_t w = cloud.width;
  const std::uint32_t s = grid.size();
  // Pass 1: moments of the valid pixels.
  PlaneAccumulator all;
  bool first = true;
  std::size_t area = 0;
  grid.ForEachPixel(c, [&](std::uint32_t i, std::uint32_t) {
    ++area;
    if (!pts[i].allFinite()) return;
    if (first) all = PlaneAccumulator(pts[i].cast<double>());
    first = false;
    all.Add(pts[i].cast<double>());
  });
  const std::size_t min_inliers = std::max<std::size_t>(3, (area + 1) / 2);
  if (all.count() < min_inliers) return false;
  const PlaneFit rough = all.Fit();
  if (!rough.valid) return false;
  const double r_centroid = (rough.centroid - rule.sensor).norm();
  const double sigma = rule.noise.Sigma(r_centroid);
  const double gamma = rule.noise_aware ? rule.k_gamma * sigma : rule.gamma;
  const double epsilon = rule.noise_aware ? rule.k_epsilon_sq * sigma * sigma : rule.epsilon;
  // Pass 2: inliers near the rough plane, each δ-connected to an earlier inlier (raster order).
  std::uint64_t mask = 0;
  cell.moments = PlaneAccumulator(rough.centroid);
  grid.ForEachPixel(c, [&](std::uint32_t i, std::uint32_t bit) {
    const Eigen::Vector3f& p = pts[i];
    if (!p.allFinite() || !(std::abs(rough.plane.SignedDistance(p.cast<double>())) < gamma)) return;
    if (mask != 0) {
      const std::uint32_t bu = bit % s, bv = bit / s;
      bool linked = false;
      auto link = [&](bool inside, std::uint32_t nbit, std::uint32_t nidx) {
        if (!linked && inside && ((mask >> nbit) & 1u) && (pts[nidx] - p).squaredNorm() < rule.delta_sq)
          linked = true;
      };
      link(bu > 0, bit - 1, i - 1);
      link(bv > 0 && bu > 0, bit - s - 1, i - w - 1);
      link(bv > 0, bit - s, i - w);
      link(bv > 0 && bu + 1 < s && (i % w) + 1 < w, bit - s + 1, i - w + 1);
      if (!linked) return;
    }
    mask |= std::uint64_t{1} << bit;
    cell.moments.Add(p.cast<double>());
  });
  if (static_cast<std::size_t>(std::popcount(mask)) < min_inliers) return false;
  const PlaneFit fit = cell.moments.Fit();
  if (!fit.valid || !(fit.mse < epsilon)) return false;
  cell.inliers = mask;
  cell.centroid = fit.centroid;
  cell.normal = fit.plane.normal;
  cell.mse = fit.mse;
  cell.covariance = cell.moments.Covariance();
  cell.sigma_sq_sum = rule.noise_aware ? static_cast<double>(cell.moments.count()) * sigma * sigma : 0.0;
  // Pass 3: bounds used by the grower's one-step test.
  double max_res = 0.0, max_rad_sq = 0.0, min_range_sq = std::numeric_limits<double>::infinity();
  grid.ForEachPixel(c, [&](std::uint32_t i, std::uint32_t bit) {
    if (!((mask >> bit) & 1u)) return;
    const Eigen::Vector3d p = pts[i].cast<double>();
    const Eigen::Vector3d q = p - cell.centroid;
    max_res = std::max(max_res, std::abs(cell.normal.dot(q)));
    max_rad_sq = std::max(max_rad_sq, q.squaredNorm());
    min_range_sq = std::min(min_range_sq, (p - rule.sensor).squaredNorm());
  });
  cell.max_residual = max_res;
  cell.radius = std::sqrt(max_rad_sq);
  cell.min_range = std::sqrt(min_range_sq);
  return true;
}

}  // namespace

CellGrid::CellGrid(const PointCloud& cloud, std::uint32_t size, const GrowRule& rule)
    : size_(size), width_(cloud.width), height_(cloud.height) {
  if (size_ == 0 || !cloud.organized()) {
    size_ = 0;
    return;
  }
  cols_ = (width_ + size_ - 1) / size_;
  rows_ = (height_ + size_ - 1) / size_;
  cells_.resize(static_cast<std::size_t>(cols_) * rows_);
  flat_.assign(cells_.size(), 0);
  for (std::uint32_t c = 0; c < cells_.size(); ++c) {
    flat_[c] = AnalyseCell(cloud, *this, c, rule, cells_[c]) ? 1 : 0;
    if (flat_[c]) flat_order_.push_back(c);
  }
  std::stable_sort(flat_order_.begin(), flat_order_.end(),
                   [this](std::uint32_t a, std::uint32_t b) { return cells_[a].mse < cells_[b].mse; });
}

}  // namespace facet::detail
