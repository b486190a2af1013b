// Seed 002 §3.1.4: d1 and d2 of eq. 18 from known normals (eq. 19), least squares and RANSAC.
#include "facet/classify/noise_constants.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "detail/neighborhood.hpp"

namespace facet::classify {
namespace {

/// Least squares over the listed rows; counts inliers over all rows.
NoiseConstants Solve(const NoiseConstantsSystem& s, const std::vector<std::size_t>& use, double tolerance) {
  NoiseConstants out;
  if (use.size() < 2) return out;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(use.size()), 2);
  Eigen::VectorXd b(static_cast<Eigen::Index>(use.size()));
  for (std::size_t i = 0; i < use.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) = s.rows[use[i]].transpose();
    b(static_cast<Eigen::Index>(i)) = std::pow(s.radii[use[i]], 3);
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);  // pseudo-inverse (§3.1.4 step 3)
  if (cod.rank() < 2) return out;
  Eigen::Vector2d d = cod.solve(b);
  if (!(d(0) >= 0 && d(1) >= 0)) {
    // Both terms of eq. 18 are non-negative by construction: the constrained minimum then lies on
    // an edge of the quadrant, one constant at 0 (two-variable non-negative least squares).
    Eigen::Vector2d best = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    double best_cost = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 2; ++j) {
      const double den = a.col(j).squaredNorm();
      if (!(den > 0)) continue;
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e(j) = std::max(0.0, a.col(j).dot(b) / den);
      const double cost = (a * e - b).squaredNorm();
      if (cost < best_cost) {
        best_cost = cost;
        best = e;
      }
    }
    d = best;
  }
  out.d1 = d(0);
  out.d2 = d(1);
  out.valid = std::isfinite(out.d1) && std::isfinite(out.d2);
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    const double r = std::cbrt(s.rows[i].dot(d));
    if (std::abs(r - s.radii[i]) <= tolerance * s.radii[i]) ++out.inliers;
  }
  return out;
}

}  // namespace

void Validate(const NoiseConstantsConfig& c) {
  Validate(c.selection);
  if (c.ransac_iterations < 1)
    throw std::invalid_argument("NoiseConstantsConfig.ransac_iterations: must be >= 1");
  if (!(c.inlier_tolerance > 0))
    throw std::invalid_argument(
        "NoiseConstantsConfig.inlier_tolerance = " + std::to_string(c.inlier_tolerance) + ": must be > 0");
}

NoiseConstantsSystem BuildNoiseConstantsSystem(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                               const NoiseConstantsConfig& config) {
  Validate(config);
  if (cloud.normals.size() != cloud.size())
    throw std::invalid_argument("BuildNoiseConstantsSystem: the cloud needs its known normals");
  const ScaleSelectionConfig& c = config.selection;
  NoiseConstantsSystem s;
  const detail::NeighborSearch index(cloud);
  detail::Neighborhood hood(cloud, index, c.k_threshold);
  for (std::size_t i : queries) {
    const Eigen::Vector3d truth = cloud.normals.at(i).cast<double>();
    if (!cloud.IsValid(i) || !truth.allFinite()) continue;
    hood.Reset(cloud.points[i], c.k_threshold);
    if (hood.cached() < c.k0) continue;
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    // (b), (c): density and curvature at k0
    const PlaneFit fit0 = hood.Moments(c.k0).Fit();
    const double s0 = hood.Distance(c.k0);
    if (!fit0.valid || !(s0 > 0)) continue;
    const double rho = c.k0 / (std::numbers::pi * s0 * s0);
    const double mu = hood.Sums(c.k0).distance / c.k0;
    const double kappa = 2.0 * std::abs(fit0.plane.SignedDistance(p)) / (mu * mu);
    if (!(kappa > 0)) continue;
    // (a): the support whose normal is closest to the known one
    double best_cos = -1.0, best_r = 0.0;
    std::size_t best_k = 0;
    for (std::size_t k = c.k0; k <= hood.cached(); ++k) {
      const PlaneFit fit = hood.Moments(k).Fit();
      const double cos = fit.valid ? std::abs(fit.plane.normal.dot(truth)) : -1.0;
      if (cos > best_cos) {
        best_cos = cos;
        best_r = hood.Distance(k);
        best_k = k;
      }
    }
    // Censored: the best support is the largest one searched (a flat surface, where any larger
    // support would do as well), so r_i is only a lower bound, not a measurement.
    if (!(best_r > 0) || best_k == hood.cached()) continue;
    const double range =
        c.assumed_range_m > 0 ? c.assumed_range_m : (p - cloud.sensor_pose.translation).norm();
    const double sigma = NoiseSigma(c.noise, range);
    s.rows.emplace_back(sigma / (kappa * std::sqrt(c.epsilon * rho)), sigma * sigma / kappa);  // eq. 19
    s.radii.push_back(best_r);
  }
  return s;
}

NoiseConstantsSystem BuildNoiseConstantsSystem(const PointCloud& cloud, std::size_t max_queries,
                                               const NoiseConstantsConfig& config) {
  if (cloud.normals.size() != cloud.size())
    throw std::invalid_argument("BuildNoiseConstantsSystem: the cloud needs its known normals");
  std::vector<std::size_t> known;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i) && cloud.normals[i].allFinite()) known.push_back(i);
  std::vector<std::size_t> queries;
  if (max_queries == 0 || known.size() <= max_queries) {
    queries = std::move(known);
  } else {  // evenly spaced: deterministic, and spread over the whole cloud
    queries.reserve(max_queries);
    for (std::size_t q = 0; q < max_queries; ++q) queries.push_back(known[q * known.size() / max_queries]);
  }
  if (queries.empty()) return {};
  return BuildNoiseConstantsSystem(cloud, queries, config);
}

void Append(NoiseConstantsSystem& system, const NoiseConstantsSystem& more) {
  system.rows.insert(system.rows.end(), more.rows.begin(), more.rows.end());
  system.radii.insert(system.radii.end(), more.radii.begin(), more.radii.end());
}

bool Usable(const NoiseConstants& k) {
  return k.valid && std::isfinite(k.d1) && std::isfinite(k.d2) && k.d1 > 0 && k.d2 >= 0;
}

NoiseConstantsResult FitNoiseConstants(const NoiseConstantsSystem& s, const NoiseConstantsConfig& config) {
  Validate(config);
  if (s.rows.size() != s.radii.size())
    throw std::invalid_argument("FitNoiseConstants: rows and radii differ");
  NoiseConstantsResult r;
  std::vector<std::size_t> all(s.rows.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  r.least_squares = Solve(s, all, config.inlier_tolerance);
  if (s.rows.size() < 2) return r;
  std::mt19937_64 rng(config.seed);
  std::uniform_int_distribution<std::size_t> pick(0, s.rows.size() - 1);
  NoiseConstants best;
  for (std::uint32_t it = 0; it < config.ransac_iterations; ++it) {
    const std::size_t a = pick(rng), b = pick(rng);
    if (a == b) continue;
    const NoiseConstants trial = Solve(s, {a, b}, config.inlier_tolerance);
    if (trial.valid && trial.inliers > best.inliers) best = trial;
  }
  if (!best.valid) return r;
  std::vector<std::size_t> inliers;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    const double fit = std::cbrt(s.rows[i].dot(Eigen::Vector2d(best.d1, best.d2)));
    if (std::abs(fit - s.radii[i]) <= config.inlier_tolerance * s.radii[i]) inliers.push_back(i);
  }
  const NoiseConstants refit = Solve(s, inliers, config.inlier_tolerance);
  r.ransac = refit.valid && refit.inliers >= best.inliers ? refit : best;
  return r;
}

}  // namespace facet::classify
