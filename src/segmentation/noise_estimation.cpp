#include "facet/segmentation/noise_estimation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "detail/finalize.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/search/kd_tree.hpp"

namespace facet {

void Validate(const NoiseEstimationConfig& c) {
  auto fail = [](const char* field, const std::string& want, double got) {
    throw std::invalid_argument(std::string("NoiseEstimationConfig.") + field + " must be " + want + ", got " +
                                std::to_string(got));
  };
  if (c.patch_px < 3 || c.patch_px > 16) fail("patch_px", "in 3..16", c.patch_px);
  if (c.patch_points < 6 || c.patch_points > 64) fail("patch_points", "in 6..64", static_cast<double>(c.patch_points));
  if (c.max_patches < 16) fail("max_patches", ">= 16", static_cast<double>(c.max_patches));
  if (c.range_bins < 1 || c.range_bins > 64) fail("range_bins", "in 1..64", static_cast<double>(c.range_bins));
  if (!(c.min_sigma_m > 0.0) || !std::isfinite(c.min_sigma_m)) fail("min_sigma_m", "finite and > 0", c.min_sigma_m);
}

namespace {

struct Patch {
  double range = 0.0;
  double sigma_sq = 0.0;  ///< λ1·n / median χ²(n − 3)
};

// Median of χ² with k degrees of freedom (Wilson–Hilferty), within 0.5 % for k >= 3.
double ChiSquareMedian(double k) {
  const double t = 1.0 - 2.0 / (9.0 * k);
  return k * t * t * t;
}

// Adds the patch of `moments` when it defines a plane.
void AddPatch(const PlaneAccumulator& moments, const Eigen::Vector3d& sensor, std::vector<Patch>& out) {
  if (moments.count() < 6) return;
  const PlaneFit fit = moments.Fit();
  if (!fit.valid) return;
  const double n = static_cast<double>(moments.count());
  out.push_back({(fit.centroid - sensor).norm(), fit.mse * n / ChiSquareMedian(n - 3.0)});
}

// Range images: in each s×s patch without invalid pixels, the range r = |p − sensor| is fitted
// by least squares with r ≈ a + b·du + c·dv over the pixel offsets. The fit has three parameters
// on a fixed grid, so RSS/σ² follows χ²(n − 3) even when the noise is as large as the patch's
// extent in space (where a 3D plane fit would tilt to absorb it); the curvature of r over a
// planar patch of a few pixels is far below the noise.
std::vector<Patch> OrganizedPatches(const PointCloud& cloud, const NoiseEstimationConfig& c,
                                    const Eigen::Vector3d& sensor) {
  const std::uint32_t s = c.patch_px;
  const std::uint32_t cols = cloud.width / s, rows = cloud.height / s;
  const std::size_t total = static_cast<std::size_t>(cols) * rows;
  const std::size_t step = std::max<std::size_t>(1, total / c.max_patches);
  const double n = static_cast<double>(s) * s;
  // Normal equations of the fixed design (1, du, dv) with du, dv centred: diagonal.
  const double half = 0.5 * (s - 1);
  double suu = 0.0;
  for (std::uint32_t k = 0; k < s; ++k) suu += (k - half) * (k - half);
  suu *= s;
  const double chi = ChiSquareMedian(n - 3.0);
  std::vector<Patch> out;
  std::vector<double> r(static_cast<std::size_t>(s) * s);
  for (std::size_t k = 0; k < total; k += step) {
    const auto u0 = static_cast<std::uint32_t>(k % cols) * s, v0 = static_cast<std::uint32_t>(k / cols) * s;
    bool whole = true;
    double sum = 0.0, su = 0.0, sv = 0.0;
    for (std::uint32_t dv = 0; dv < s && whole; ++dv)
      for (std::uint32_t du = 0; du < s; ++du) {
        const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(v0 + dv) * cloud.width + u0 + du];
        if (!p.allFinite()) {
          whole = false;
          break;
        }
        const double range = (p.cast<double>() - sensor).norm();
        r[dv * s + du] = range;
        sum += range;
        su += (du - half) * range;
        sv += (dv - half) * range;
      }
    if (!whole) continue;
    const double a = sum / n, b = su / suu, cc = sv / suu;
    double rss = 0.0;
    for (std::uint32_t dv = 0; dv < s; ++dv)
      for (std::uint32_t du = 0; du < s; ++du) {
        const double e = r[dv * s + du] - (a + b * (du - half) + cc * (dv - half));
        rss += e * e;
      }
    out.push_back({a, rss / chi});
  }
  return out;
}

std::vector<Patch> UnorganizedPatches(const PointCloud& cloud, const NoiseEstimationConfig& c,
                                      const Eigen::Vector3d& sensor) {
  const search::KdTree tree(cloud);
  std::vector<Patch> out;
  if (tree.size() < c.patch_points) return out;
  const std::size_t step = std::max<std::size_t>(1, cloud.size() / c.max_patches);
  std::vector<search::Neighbor> nn;
  for (std::size_t i = 0; i < cloud.size(); i += step) {
    if (!cloud.IsValid(i)) continue;
    tree.Nearest(cloud.points[i], c.patch_points, nn);
    PlaneAccumulator m(cloud.points[i].cast<double>());
    for (const auto& q : nn) m.Add(cloud.points[q.index].cast<double>());
    AddPatch(m, sensor, out);
  }
  return out;
}

// σ(r) = a + b·r + c·r², a, b, c >= 0, least squares relative to each bin's σ: the best of the
// unconstrained fits on every subset of the three terms whose coefficients are all >= 0.
RangeNoiseModel FitModel(const std::vector<NoiseBin>& bins) {
  RangeNoiseModel best{0.0, 0.0, 0.0};
  double best_cost = std::numeric_limits<double>::infinity();
  for (int subset = 1; subset < 8; ++subset) {
    std::vector<int> terms;
    for (int t = 0; t < 3; ++t)
      if (subset & (1 << t)) terms.push_back(t);
    if (terms.size() > bins.size()) continue;
    Eigen::MatrixXd A(static_cast<Eigen::Index>(bins.size()), static_cast<Eigen::Index>(terms.size()));
    Eigen::VectorXd y(static_cast<Eigen::Index>(bins.size()));
    for (std::size_t k = 0; k < bins.size(); ++k) {
      const double w = 1.0 / bins[k].sigma_m;
      for (std::size_t t = 0; t < terms.size(); ++t)
        A(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(t)) = w * std::pow(bins[k].range_m, terms[t]);
      y(static_cast<Eigen::Index>(k)) = 1.0;
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
    if ((x.array() < 0.0).any() || !x.allFinite()) continue;
    const double cost = (A * x - y).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      double coef[3] = {0.0, 0.0, 0.0};
      for (std::size_t t = 0; t < terms.size(); ++t) coef[terms[t]] = x(static_cast<Eigen::Index>(t));
      best = {coef[0], coef[1], coef[2]};
    }
  }
  return best;
}

}  // namespace

NoiseEstimate EstimateRangeNoise(const PointCloud& cloud, const NoiseEstimationConfig& config) {
  Validate(config);
  cloud.CheckConsistent();
  const Eigen::Vector3d sensor = detail::SensorOrigin(cloud);
  std::vector<Patch> patches = cloud.organized() && cloud.width >= config.patch_px && cloud.height >= config.patch_px
                                   ? OrganizedPatches(cloud, config, sensor)
                                   : UnorganizedPatches(cloud, config, sensor);
  NoiseEstimate e;
  e.patches = patches.size();
  if (patches.size() < 16) return e;
  std::sort(patches.begin(), patches.end(), [](const Patch& a, const Patch& b) { return a.range < b.range; });
  const std::size_t bins = std::min(config.range_bins, patches.size() / 8);
  for (std::size_t b = 0; b < bins; ++b) {
    const std::size_t lo = patches.size() * b / bins, hi = patches.size() * (b + 1) / bins;
    std::vector<double> s;
    for (std::size_t k = lo; k < hi; ++k) s.push_back(patches[k].sigma_sq);
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), s.end());
    const double sigma = std::max(std::sqrt(s[s.size() / 2]), config.min_sigma_m);
    e.bins.push_back({patches[(lo + hi) / 2].range, sigma, hi - lo});
  }
  e.model = FitModel(e.bins);
  e.model.a_m = std::max(e.model.a_m, config.min_sigma_m);
  e.valid = true;
  return e;
}

}  // namespace facet
