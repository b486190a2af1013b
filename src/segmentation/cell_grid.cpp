#include "detail/cell_grid.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "detail/finalize.hpp"
#include "detail/region_grower.hpp"

namespace facet::detail {

namespace {

// Moments of up to 64 points about an origin, the six distinct second moments only.
struct CellSums {
  std::uint64_t n = 0;
  double x = 0, y = 0, z = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  void Add(double qx, double qy, double qz) {
    ++n;
    x += qx, y += qy, z += qz;
    xx += qx * qx, xy += qx * qy, xz += qx * qz, yy += qy * qy, yz += qy * qz, zz += qz * qz;
  }
  PlaneAccumulator Moments(const Eigen::Vector3d& origin) const {
    Eigen::Matrix3d sq;
    sq << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return PlaneAccumulator::FromSums(origin, n, Eigen::Vector3d(x, y, z), sq);
  }
};

// Fills `cell` and returns whether it is flat under `rule` (see the file comment). The valid
// pixels are gathered once into local arrays (a cell has at most 8×8 = 64 pixels); when every
// valid pixel is an inlier (the common case on a planar surface) the rough fit is the cell's fit.
bool AnalyseCell(const PointCloud& cloud, const CellGrid& grid, std::uint32_t c, const GrowRule& rule,
                 Cell& cell) {
  const auto& pts = cloud.points;
  const std::uint32_t w = cloud.width;
  const std::uint32_t s = grid.size();
  std::array<std::uint32_t, 64> pixel, bit_of;
  std::size_t nv = 0, area = 0;
  grid.ForEachPixel(c, [&](std::uint32_t i, std::uint32_t bit) {
    ++area;
    if (IsFinitePoint(pts[i])) {
      pixel[nv] = i;
      bit_of[nv++] = bit;
    }
  });
  const std::size_t min_inliers = std::max<std::size_t>(3, (area + 1) / 2);
  if (nv < min_inliers) return false;
  // Pass 1: moments of the valid pixels, about the first one (keeps the sums accurate).
  const Eigen::Vector3d origin = pts[pixel[0]].cast<double>();
  CellSums all;
  for (std::size_t k = 0; k < nv; ++k) {
    const Eigen::Vector3f& p = pts[pixel[k]];
    all.Add(p.x() - origin.x(), p.y() - origin.y(), p.z() - origin.z());
  }
  const PlaneFit rough = all.Moments(origin).Fit();
  if (!rough.valid) return false;
  const double r_centroid = (rough.centroid - rule.sensor).norm();
  const double sigma = rule.noise.Sigma(r_centroid);
  const double gamma = rule.noise_aware ? rule.k_gamma * sigma : rule.gamma;
  const double epsilon = rule.noise_aware ? rule.k_epsilon_sq * sigma * sigma : rule.epsilon;
  // Pass 2: inliers near the rough plane, each δ-connected to an earlier inlier (raster order).
  const double nx = rough.plane.normal.x(), ny = rough.plane.normal.y(), nz = rough.plane.normal.z();
  const double rd = rough.plane.d;
  std::uint64_t mask = 0;
  std::size_t inliers = 0;
  for (std::size_t k = 0; k < nv; ++k) {
    const std::uint32_t i = pixel[k], bit = bit_of[k];
    const Eigen::Vector3f& p = pts[i];
    const double px = p.x(), py = p.y(), pz = p.z();
    if (!(std::abs(nx * px + ny * py + nz * pz + rd) < gamma)) continue;
    if (mask != 0) {
      const std::uint32_t bu = bit % s, bv = bit / s;
      auto linked = [&](std::uint32_t nbit, std::uint32_t nidx) {
        return ((mask >> nbit) & 1u) && (pts[nidx] - p).squaredNorm() < rule.delta_sq;
      };
      if (!((bu > 0 && linked(bit - 1, i - 1)) || (bv > 0 && bu > 0 && linked(bit - s - 1, i - w - 1)) ||
            (bv > 0 && linked(bit - s, i - w)) ||
            (bv > 0 && bu + 1 < s && (i % w) + 1 < w && linked(bit - s + 1, i - w + 1))))
        continue;
    }
    mask |= std::uint64_t{1} << bit;
    ++inliers;
  }
  if (inliers < min_inliers) return false;
  PlaneFit fit;
  if (inliers == nv) {  // the same sums in the same order: the rough fit is exact
    cell.moments = all.Moments(origin);
    fit = rough;
  } else {
    CellSums in;
    for (std::size_t k = 0; k < nv; ++k) {
      if (!((mask >> bit_of[k]) & 1u)) continue;
      const Eigen::Vector3f& p = pts[pixel[k]];
      in.Add(p.x() - origin.x(), p.y() - origin.y(), p.z() - origin.z());
    }
    cell.moments = in.Moments(origin);
    fit = cell.moments.Fit();
  }
  if (!fit.valid || !(fit.mse < epsilon)) return false;
  cell.inliers = mask;
  cell.centroid = fit.centroid;
  cell.normal = fit.plane.normal;
  cell.mse = fit.mse;
  cell.covariance = cell.moments.Covariance();
  cell.sigma_sq_sum = rule.noise_aware ? static_cast<double>(cell.moments.count()) * sigma * sigma : 0.0;
  // Pass 3: bounds used by the grower's one-step test (scalar: no temporaries per pixel).
  const double cx = cell.centroid.x(), cy = cell.centroid.y(), cz = cell.centroid.z();
  const double fx = cell.normal.x(), fy = cell.normal.y(), fz = cell.normal.z();
  const double sx = rule.sensor.x(), sy = rule.sensor.y(), sz = rule.sensor.z();
  double max_res = 0.0, max_rad_sq = 0.0, min_range_sq = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < nv; ++k) {
    if (!((mask >> bit_of[k]) & 1u)) continue;
    const Eigen::Vector3f& p = pts[pixel[k]];
    const double px = p.x(), py = p.y(), pz = p.z();
    const double qx = px - cx, qy = py - cy, qz = pz - cz;
    max_res = std::max(max_res, std::abs(fx * qx + fy * qy + fz * qz));
    max_rad_sq = std::max(max_rad_sq, qx * qx + qy * qy + qz * qz);
    const double ex = px - sx, ey = py - sy, ez = pz - sz;
    min_range_sq = std::min(min_range_sq, ex * ex + ey * ey + ez * ez);
  }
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
