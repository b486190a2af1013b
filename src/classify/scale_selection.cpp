// Seed 002 §3.1.5: the optimal support size per point (eq. 18) with damped updates (eq. 20).
#include "facet/classify/scale_selection.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "detail/first_neighbors.hpp"
#include "detail/neighborhood.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/core/validate.hpp"

namespace facet::classify {
namespace {

/// A flat neighbourhood has κ = 0 and r* = ∞; this floor [1/m] keeps r* finite (k is capped anyway).
constexpr double kMinCurvature = 1e-9;

/// One iteration's view of the neighbourhood of the k nearest: what eq. 18/20 read (the plane's
/// normal for d, the mean distance μ, the radius for ρ), its degeneracy, and the features if it is
/// the chosen one. The eigen solve is Eigen's closed-form `computeDirect` on the covariance built
/// from the prefix sums (the same solver, and so the same bits, as PlaneAccumulator::Fit).
struct Step {
  ScaleStatus status = ScaleStatus::kConverged;
  double radius = 0.0;          ///< [m] distance to the k-th nearest
  double plane_distance = 0.0;  ///< [m] d: the query's distance to the fitted plane
  double mean_distance = 0.0;   ///< [m] μ: mean distance of the k nearest to the query
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< [m²] ascending, clamped at 0 (as PlaneFit's)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();       ///< unit, either orientation (not for collinear)
};

/// k rounded to the nearest integer, halves away from zero, for finite k >= 0 (std::lround's
/// result, without its library call).
std::size_t RoundCount(double k) {
  const auto t = static_cast<std::size_t>(k);
  return t + (k - static_cast<double>(t) >= 0.5 ? 1 : 0);
}

using detail::BuildFirstNeighbors;
using detail::FirstNeighbors;
using detail::kGatherRows;
using detail::LeafOrder;

Step Evaluate(detail::Neighborhood& hood, std::size_t k) {
  Step s;
  s.radius = hood.Distance(k);
  if (!(s.radius > 0.0)) {
    s.status = ScaleStatus::kDuplicates;
    return s;
  }
  // PlaneAccumulator's centroid and covariance, about the query (the query is the origin, so the
  // query's offset from the centroid is −mean).
  const detail::Neighborhood::Prefix& p = hood.Sums(k);
  const double n = static_cast<double>(k);
  const Eigen::Vector3d mean = p.sum / n;
  const double xy = p.xy / n - mean.x() * mean.y(), xz = p.xz / n - mean.x() * mean.z(),
               yz = p.yz / n - mean.y() * mean.z();
  Eigen::Matrix3d cov;
  cov << p.xx / n - mean.x() * mean.x(), xy, xz, xy, p.yy / n - mean.y() * mean.y(), yz, xz, yz,
      p.zz / n - mean.z() * mean.z();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d lambda = es.eigenvalues();
  s.eigenvalues = lambda.cwiseMax(0.0);
  // PlaneAccumulator::Fit's collinearity rule (SpansAPlane).
  if (k < 3 || !SpansAPlane(s.eigenvalues)) {
    s.status = ScaleStatus::kCollinear;
    return s;
  }
  s.normal = es.eigenvectors().col(0);
  s.plane_distance = std::abs(s.normal.dot(mean));
  s.mean_distance = p.distance / n;
  return s;
}

/// The previous query's outcome, for ScaleSelectionConfig::warm_start.
struct WarmStart {
  std::size_t k = 0;  ///< its chosen k; 0: none (cold start at k0)
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
};

PointScale SelectOne(const PointCloud& cloud, detail::Neighborhood& hood, std::size_t index,
                     const ScaleSelectionConfig& c, const FirstNeighbors& first, const WarmStart& warm,
                     std::vector<double>* history) {
  PointScale out;
  if (!cloud.IsValid(index)) return out;
  const Eigen::Vector3f& p = cloud.points[index];
  const Eigen::Vector3d pd = p.cast<double>();
  const double range =
      c.assumed_range_m > 0 ? c.assumed_range_m : (pd - cloud.sensor_pose.translation).norm();
  const double sigma = NoiseSigma(c.noise, range);
  // k0 + 1 first (the query and k0 others): larger k are fetched on demand, and a first search
  // of 2·k0 cost more than the re-fetches it saved (bench/classify, ~8 %).
  if (const FirstNeighbors::Row row = first.RowOf(index); row.indices != nullptr)
    hood.ResetFromRow(static_cast<std::uint32_t>(index), row.indices, row.size, row.complete_squared);
  else
    hood.Reset(p, static_cast<std::size_t>(c.k0) + 1);
  if (hood.cached() < c.k_min) {
    out.status = ScaleStatus::kTooFewNeighbors;
    return out;
  }
  const auto clamp_k = [&](double k) { return std::clamp<std::size_t>(RoundCount(k), c.k_min, hood.cap()); };
  // One iteration's outcome depends only on its ki (the prefix moments and the count within r*
  // are functions of the neighbour set), so a ki met again, as in oscillations between two
  // sizes, is looked up instead of recomputed: the same numbers, fewer solves and counts.
  struct Visit {
    std::size_t k = 0;
    Step step;
    double k_star = 0.0;
  };
  std::array<Visit, 12> visits;
  std::size_t visited = 0;
  const auto evaluate = [&](std::size_t kk) -> Visit& {
    for (std::size_t v = 0; v < visited; ++v)
      if (visits[v].k == kk) return visits[v];
    if (visited == visits.size()) visited = 0;  // more sizes than slots: start over (rare)
    visits[visited] = Visit{kk, Evaluate(hood, kk), -1.0};
    return visits[visited++];
  };
  double k = static_cast<double>(c.k0);
  if (warm.k > 0) {
    // The previous query is a neighbour when it is among this one's k0 + 1 nearest (the list holds
    // the query itself first). Its k, limited to the neighbours at hand (the first search's list),
    // is the start: a warm start never costs a search of its own.
    const std::size_t first_k = std::min<std::size_t>(static_cast<std::size_t>(c.k0) + 1, hood.cached());
    if ((warm.point - p).cast<double>().norm() <= hood.Distance(first_k))
      k = static_cast<double>(std::min(warm.k, hood.cached()));
  }
  std::size_t ki = clamp_k(k);
  out.status = ScaleStatus::kMaxIterations;
  Step step;
  for (std::uint32_t it = 0; it < c.max_count; ++it) {
    ki = std::min(clamp_k(k), hood.Ensure(clamp_k(k)));
    if (history != nullptr) history->push_back(static_cast<double>(ki));
    out.iterations = it + 1;
    Visit& visit = evaluate(ki);
    step = visit.step;
    if (step.status != ScaleStatus::kConverged) break;
    if (visit.k_star < 0.0) {
      const double rho = static_cast<double>(ki) / (std::numbers::pi * step.radius * step.radius);
      const double d = step.plane_distance;
      const double mu = step.mean_distance;
      const double kappa = std::max(2.0 * d / (mu * mu), kMinCurvature);  // κ = 2d/μ² (§3.1.4 c)
      const double r_star = OptimalRadius(c.d1, c.d2, c.epsilon, sigma, rho, kappa);  // eq. 18
      visit.k_star = static_cast<double>(hood.CountWithin(r_star));
    }
    const double k_next = c.gamma * visit.k_star + (1.0 - c.gamma) * k;  // eq. 20
    if (clamp_k(k_next) == ki) {
      out.status = ScaleStatus::kConverged;
      break;
    }
    k = k_next;
  }
  if (step.status == ScaleStatus::kConverged && out.status == ScaleStatus::kMaxIterations) {
    ki = std::min(clamp_k(k), hood.Ensure(clamp_k(k)));  // the last update, not yet evaluated
    step = evaluate(ki).step;
  }
  if (step.status != ScaleStatus::kConverged) out.status = step.status;
  out.k = static_cast<std::uint32_t>(ki);
  out.radius_m = static_cast<float>(step.radius);
  if (!HasEigenvalues(out.status)) return out;
  out.eigenvalues = step.eigenvalues;
  if (out.status == ScaleStatus::kCollinear) return out;
  Eigen::Vector3d n = step.normal;
  if (n.dot(cloud.sensor_pose.translation - pd) < 0.0) n = -n;
  out.normal = n.cast<float>();
  return out;
}

}  // namespace

void Validate(const ScaleSelectionConfig& c) {
  RequireConfig("ScaleSelectionConfig", c.d1 > 0 && std::isfinite(c.d1), "d1", c.d1, "> 0");
  RequireConfig("ScaleSelectionConfig", c.d2 >= 0 && std::isfinite(c.d2), "d2", c.d2, ">= 0");
  RequireConfig("ScaleSelectionConfig", c.epsilon > 0 && c.epsilon < 1, "epsilon", c.epsilon, "in (0, 1)");
  RequireConfig("ScaleSelectionConfig", c.gamma > 0 && c.gamma <= 1, "gamma", c.gamma, "in (0, 1]");
  RequireConfig("ScaleSelectionConfig", c.k_min >= 3, "k_min", c.k_min, ">= 3");
  RequireConfig("ScaleSelectionConfig", c.k_threshold >= c.k_min && c.k_threshold <= 100000, "k_threshold",
                c.k_threshold, ">= k_min and <= 100000");
  RequireConfig("ScaleSelectionConfig", c.k0 >= c.k_min && c.k0 <= c.k_threshold, "k0", c.k0,
                "in [k_min, k_threshold]");
  RequireConfig("ScaleSelectionConfig", c.max_count >= 1 && c.max_count <= 1000, "max_count", c.max_count,
                "in [1, 1000]");
  RequireConfig("ScaleSelectionConfig", c.assumed_range_m >= 0 && std::isfinite(c.assumed_range_m),
                "assumed_range_m", c.assumed_range_m, ">= 0");
  Validate(c.noise);
}

std::string ToString(ScaleStatus s) {
  switch (s) {
    case ScaleStatus::kConverged:
      return "converged";
    case ScaleStatus::kMaxIterations:
      return "max_iterations";
    case ScaleStatus::kCollinear:
      return "collinear";
    case ScaleStatus::kTooFewNeighbors:
      return "too_few_neighbors";
    case ScaleStatus::kDuplicates:
      return "duplicates";
    case ScaleStatus::kInvalidPoint:
      return "invalid_point";
  }
  return "unknown";
}

double OptimalRadius(double d1, double d2, double epsilon, double sigma_n, double density, double curvature) {
  const double bound = (d1 * sigma_n / std::sqrt(epsilon * density) + d2 * sigma_n * sigma_n) / curvature;
  return std::cbrt(bound);
}

ScaleSelectionResult SelectScales(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                  const ScaleSelectionConfig& config, std::vector<double>* k_history) {
  Validate(config);
  for (std::size_t q : queries)
    if (q >= cloud.size()) throw std::invalid_argument("SelectScales: query index out of range");
  ScaleSelectionResult r;
  r.points.resize(queries.size());
  const detail::NeighborSearch index(cloud);
  detail::Neighborhood hood(cloud, index, config.k_threshold);
  // Queries in the index's leaf order (each result still goes to its query's slot): consecutive
  // queries are neighbours, so their searches read the same memory and the previous query bounds
  // the next one's first search (Neighborhood::Reset). Results do not depend on the order.
  const std::vector<std::size_t> order = LeafOrder(index, cloud.size(), queries);
  const FirstNeighbors first = BuildFirstNeighbors(cloud, index, queries, order, config);
  if (first.grid) hood.UseGrid(&*first.grid, kGatherRows);
  WarmStart warm;
  for (std::size_t q : order) {
    const bool last = q + 1 == queries.size();
    if (last && k_history != nullptr) k_history->clear();
    const PointScale& s = r.points[q] =
        SelectOne(cloud, hood, queries[q], config, first, warm, last ? k_history : nullptr);
    if (!config.warm_start) continue;
    const bool has_k = s.status == ScaleStatus::kConverged || s.status == ScaleStatus::kMaxIterations;
    warm.k = has_k ? s.k : 0;
    warm.point = cloud.points[queries[q]];
  }
  for (const PointScale& p : r.points) {
    if (p.status == ScaleStatus::kConverged) ++r.converged;
    if (!HasEigenvalues(p.status)) ++r.degenerate;
  }
  return r;
}

ScaleSelectionResult SelectScales(const PointCloud& cloud, const ScaleSelectionConfig& config) {
  std::vector<std::size_t> all(cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return SelectScales(cloud, all, config);
}

}  // namespace facet::classify
