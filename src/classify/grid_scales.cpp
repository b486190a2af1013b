// The fast path of scale selection (eq. 18/20) and of the fixed-radius neighbourhoods: moments
// from multi-resolution voxel grids (see grid_scales.hpp for the approximations).
#include "facet/classify/grid_scales.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "detail/moment_grid.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/core/validate.hpp"

namespace facet::classify {
namespace {

using detail::MomentGrid;
using detail::Moments;

constexpr double kHalfWidthPerRadius = 0.88622692545275801;  // √π / 2: square and disc of equal area
/// [m] the cell size whose cube of `block` cells per side holds the neighbourhood of radius r, and back.
double CellOfRadius(double r, int block) { return 2.0 * kHalfWidthPerRadius * r / block; }
double RadiusOfCell(double cell, int block) { return cell * block / (2.0 * kHalfWidthPerRadius); }
constexpr double kGridCurvatureFloor = 1e-9;                  // [1/m], as the exact path's floor
constexpr double kMaxCellsPerAxis = 1073741824.0;             // 2^30: cell indices stay in int32
/// Most adaptive levels: max_radius_m <= 1000 min_radius_m gives at most 2 log2(1000) + 1 = 20.
constexpr std::size_t kMaxLevels = 21;

/// The valid points relative to the lower corner of their bounds, and their extent.
struct RelativeCloud {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;
  std::vector<std::int64_t> index_of;  ///< per cloud point: index into points, −1 if invalid
  double extent = 0.0;                 ///< [m] largest side of the bounds
};

RelativeCloud Relative(const PointCloud& cloud) {
  RelativeCloud r;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i)) {
      lo = lo.cwiseMin(cloud.points[i].cast<double>());
      hi = hi.cwiseMax(cloud.points[i].cast<double>());
    }
  if (lo.x() <= hi.x()) {
    r.origin = lo;
    r.extent = (hi - lo).maxCoeff();
  }
  r.index_of.assign(cloud.size(), -1);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i)) {
      r.index_of[i] = static_cast<std::int64_t>(r.points.size());
      r.points.push_back(cloud.points[i].cast<double>() - r.origin);
    }
  return r;
}

void CheckCell(const RelativeCloud& rc, double cell_m) {
  if (rc.extent / cell_m >= kMaxCellsPerAxis - 2)
    throw std::invalid_argument("grid scales: the cloud's extent " + std::to_string(rc.extent) +
                                " m is too large for a grid cell of " + std::to_string(cell_m) + " m");
}

/// Plane fit of weighted moments: the same rules as PlaneAccumulator::Fit (collinear threshold),
/// through three pseudo-points about the mean with the same covariance.
PlaneFit FitMoments(const Moments& m) {
  return PlaneAccumulator::FromSums(m.Mean(), 3, Eigen::Vector3d::Zero(), 3.0 * m.Covariance()).Fit();
}

/// The status, eigenvalues and normal (not yet oriented) of one neighbourhood's moments.
PointScale FromMoments(const Moments& m, double radius_m, std::uint32_t k_min, PlaneFit* fit_out = nullptr) {
  PointScale s;
  s.k = static_cast<std::uint32_t>(std::lround(std::max(m.n, 0.0)));
  s.radius_m = static_cast<float>(radius_m);
  s.iterations = 1;
  if (m.n < static_cast<double>(k_min) || m.n < 3.0) {
    s.status = ScaleStatus::kTooFewNeighbors;
    return s;
  }
  const PlaneFit fit = FitMoments(m);
  const double h = kHalfWidthPerRadius * radius_m;
  if (!(fit.eigenvalues.sum() > 1e-12 * h * h)) {
    s.status = ScaleStatus::kDuplicates;
    return s;
  }
  s.eigenvalues = fit.eigenvalues;
  s.status = fit.valid ? ScaleStatus::kConverged : ScaleStatus::kCollinear;
  if (fit.valid) s.normal = fit.plane.normal.cast<float>();
  if (fit_out != nullptr) *fit_out = fit;
  return s;
}

/// The adaptive levels: half-widths h0·√2^j, j = 0..L−1, two chains of doublings.
std::vector<MomentGrid> BuildLevels(const RelativeCloud& rc, const GridScaleConfig& g) {
  const double h0 = CellOfRadius(g.min_radius_m, g.cells_per_side);
  CheckCell(rc, h0);
  const std::size_t count = std::min(
      kMaxLevels, static_cast<std::size_t>(std::floor(2.0 * std::log2(g.max_radius_m / g.min_radius_m))) + 1);
  std::vector<MomentGrid> levels;
  levels.reserve(count);
  levels.emplace_back(rc.points, h0);
  if (count > 1) levels.emplace_back(rc.points, h0 * std::numbers::sqrt2);
  while (levels.size() < count) levels.push_back(levels[levels.size() - 2].Coarsened());
  return levels;
}

/// One query position's cube moments per level, computed on first use.
class LevelMoments {
 public:
  LevelMoments(const std::vector<MomentGrid>& levels, const Eigen::Vector3d& q, int block)
      : levels_(levels), q_(q), block_(block) {}
  std::size_t size() const { return levels_.size(); }
  const Moments& At(std::size_t j) {
    if (!have_[j]) {
      moments_[j] = levels_[j].BoxAround(q_, block_);
      log_count_[j] = std::log(std::max(moments_[j].n, 1e-3));
      have_[j] = true;
    }
    return moments_[j];
  }
  double Radius(std::size_t j) const { return RadiusOfCell(levels_[j].cell(), block_); }
  /// Count within radius r [m]: linear between levels, ∝ r² (surface) beyond the ends.
  double CountAt(double r) {
    const double x = 2.0 * std::log2(r / Radius(0));
    if (!(x > 0)) return At(0).n * (r / Radius(0)) * (r / Radius(0));
    const std::size_t top = size() - 1;
    if (x >= static_cast<double>(top)) return At(top).n * (r / Radius(top)) * (r / Radius(top));
    const auto a = static_cast<std::size_t>(x);
    const double t = x - static_cast<double>(a);
    return (1.0 - t) * At(a).n + t * At(a + 1).n;
  }
  /// The level whose count is nearest `target` (in ratio), searched from `j`: up to the first
  /// level with at least `target` (counts grow with the level), then the nearer of it and the
  /// one below.
  std::size_t Nearest(double target, std::size_t j) {
    while (j + 1 < size() && At(j).n < target) ++j;
    while (j > 0 && At(j - 1).n >= target) --j;
    const double log_target = std::log(target);
    if (j > 0 && At(j - 1).n > 0 && std::abs(log_count_[j - 1] - log_target) < std::abs(log_count_[j] - log_target))
      --j;
    return j;
  }

 private:
  const std::vector<MomentGrid>& levels_;
  Eigen::Vector3d q_;
  int block_;
  std::array<Moments, kMaxLevels> moments_;
  std::array<double, kMaxLevels> log_count_{};
  std::array<bool, kMaxLevels> have_{};
};

/// Eq. 18/20 on the levels at relative position q (sensor noise σ at q's range).
PointScale AdaptiveAt(const std::vector<MomentGrid>& levels, const Eigen::Vector3d& q, double sigma,
                      const ScaleSelectionConfig& c, int block) {
  LevelMoments lm(levels, q, block);
  const std::size_t top = lm.size() - 1;
  if (lm.At(top).n < static_cast<double>(c.k_min)) {
    PointScale s;
    s.status = ScaleStatus::kTooFewNeighbors;
    s.k = static_cast<std::uint32_t>(std::lround(lm.At(top).n));
    return s;
  }
  const double k_lo = c.k_min, k_hi = c.k_threshold;
  double k = c.k0;
  std::size_t j = lm.Nearest(k, lm.size() / 3);
  ScaleStatus status = ScaleStatus::kMaxIterations;
  std::uint32_t iterations = 0;
  PointScale s;
  for (std::uint32_t it = 0; it < c.max_count; ++it) {
    iterations = it + 1;
    PlaneFit fit;
    s = FromMoments(lm.At(j), lm.Radius(j), 3, &fit);
    if (s.status != ScaleStatus::kConverged) break;
    const Moments& m = lm.At(j);
    const double r = lm.Radius(j);
    const double rho = m.n / (std::numbers::pi * r * r);
    const double d = std::abs(fit.plane.normal.dot(q - m.Mean()));
    const double mu2 = (8.0 / 9.0) * (m.Covariance().trace() + (m.Mean() - q).squaredNorm());
    const double kappa = std::max(2.0 * d / mu2, kGridCurvatureFloor);  // κ = 2d/μ² (§3.1.4 c)
    const double r_star = OptimalRadius(c.d1, c.d2, c.epsilon, sigma, rho, kappa);  // eq. 18
    const double k_next = std::clamp(c.gamma * lm.CountAt(r_star) + (1.0 - c.gamma) * k, k_lo, k_hi);  // eq. 20
    const std::size_t next = lm.Nearest(k_next, j);
    if (next == j) {
      status = ScaleStatus::kConverged;
      break;
    }
    k = k_next;
    j = next;
  }
  if (s.status == ScaleStatus::kConverged && status == ScaleStatus::kMaxIterations)
    s = FromMoments(lm.At(j), lm.Radius(j), 3);  // the last update, not yet evaluated
  if (s.status == ScaleStatus::kConverged) s.status = status;
  s.iterations = iterations;
  return s;
}

/// Runs `compute(position, PointScale* one_per_result)` once per share cell (or per query) and
/// fills `out` (one result per scale), orienting normals towards the sensor per point.
template <typename Compute>
void ForEachShared(const PointCloud& cloud, const RelativeCloud& rc, const std::vector<std::size_t>& queries,
                   const GridScaleConfig& g, std::vector<ScaleSelectionResult>& out, Compute compute) {
  const std::size_t scales = out.size();
  for (auto& r : out) r.points.assign(queries.size(), PointScale{});
  std::optional<MomentGrid> share;
  if (g.share_cell_m > 0) {
    CheckCell(rc, g.share_cell_m);
    share.emplace(rc.points, g.share_cell_m);
  }
  std::vector<std::int64_t> slot_of(share ? share->cells() : 0, -1);  // share cell → cached scales
  std::vector<PointScale> cache, fresh(scales);
  const Eigen::Vector3d sensor = cloud.sensor_pose.translation - rc.origin;
  for (std::size_t qi = 0; qi < queries.size(); ++qi) {
    const std::size_t i = queries[qi];
    if (i >= cloud.size()) throw std::invalid_argument("grid scales: query index out of range");
    if (rc.index_of[i] < 0) continue;  // kInvalidPoint
    const Eigen::Vector3d& p = rc.points[static_cast<std::size_t>(rc.index_of[i])];
    const PointScale* computed = fresh.data();
    if (share) {
      const std::size_t cell = share->IndexOf(share->KeyOf(p));
      if (slot_of[cell] < 0) {
        slot_of[cell] = static_cast<std::int64_t>(cache.size());
        cache.resize(cache.size() + scales);
        compute(share->At(cell).Mean(), &cache[cache.size() - scales]);
      }
      computed = &cache[static_cast<std::size_t>(slot_of[cell])];
    } else {
      compute(p, fresh.data());
    }
    for (std::size_t s = 0; s < scales; ++s) {
      PointScale& ps = out[s].points[qi];
      ps = computed[s];
      if (ps.status == ScaleStatus::kConverged || ps.status == ScaleStatus::kMaxIterations)
        if (ps.normal.cast<double>().dot(sensor - p) < 0.0) ps.normal = -ps.normal;
    }
  }
  for (auto& r : out)
    for (const PointScale& s : r.points) {
      if (s.status == ScaleStatus::kConverged) ++r.converged;
      if (!HasEigenvalues(s.status)) ++r.degenerate;
    }
}

}  // namespace

void Validate(const GridScaleConfig& g) {
  RequireConfig("GridScaleConfig", g.share_cell_m >= 0 && std::isfinite(g.share_cell_m), "share_cell_m",
                g.share_cell_m, ">= 0");
  RequireConfig("GridScaleConfig", g.min_radius_m > 0 && std::isfinite(g.min_radius_m), "min_radius_m",
                g.min_radius_m, "> 0");
  RequireConfig("GridScaleConfig", g.max_radius_m > g.min_radius_m && g.max_radius_m <= 1000 * g.min_radius_m,
                "max_radius_m", g.max_radius_m, "> min_radius_m and <= 1000 min_radius_m");
  RequireConfig("GridScaleConfig", g.cells_per_side >= 2 && g.cells_per_side <= 8, "cells_per_side",
                g.cells_per_side, "in [2, 8]");
}

ScaleSelectionResult GridSelectScales(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                      const ScaleSelectionConfig& selection, const GridScaleConfig& grid) {
  Validate(selection);
  Validate(grid);
  const RelativeCloud rc = Relative(cloud);
  std::vector<ScaleSelectionResult> out(1);
  const std::vector<MomentGrid> levels = BuildLevels(rc, grid);
  const Eigen::Vector3d sensor = cloud.sensor_pose.translation - rc.origin;
  ForEachShared(cloud, rc, queries, grid, out, [&](const Eigen::Vector3d& q, PointScale* scale) {
    const double range = selection.assumed_range_m > 0 ? selection.assumed_range_m : (q - sensor).norm();
    *scale = AdaptiveAt(levels, q, NoiseSigma(selection.noise, range), selection, grid.cells_per_side);
  });
  return std::move(out[0]);
}

std::vector<ScaleSelectionResult> GridMultiRadiusScales(const PointCloud& cloud,
                                                        const std::vector<std::size_t>& queries,
                                                        const std::vector<double>& radii_m,
                                                        const FixedScaleConfig& fixed,
                                                        const GridScaleConfig& grid) {
  if (radii_m.empty()) throw std::invalid_argument("GridMultiRadiusScales: no radius");
  for (double r : radii_m) {
    FixedScaleConfig c = fixed;
    c.radius_m = r;
    Validate(c);
  }
  Validate(grid);
  const RelativeCloud rc = Relative(cloud);
  std::vector<MomentGrid> grids;
  if (!rc.points.empty())
    for (double r : radii_m) {
      CheckCell(rc, CellOfRadius(r, grid.cells_per_side));
      grids.emplace_back(rc.points, CellOfRadius(r, grid.cells_per_side));
    }
  std::vector<ScaleSelectionResult> out(radii_m.size());
  ForEachShared(cloud, rc, queries, grid, out, [&](const Eigen::Vector3d& q, PointScale* scales) {
    for (std::size_t j = 0; j < grids.size(); ++j) scales[j] = FromMoments(grids[j].BoxAround(q, grid.cells_per_side), radii_m[j], fixed.k_min);
  });
  return out;
}

}  // namespace facet::classify
