// Seed 002 §3.1.5: the optimal support size per point (eq. 18) with damped updates (eq. 20).
#include "facet/classify/scale_selection.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "detail/neighborhood.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/core/validate.hpp"
#include "facet/search/neighbor_table.hpp"
#include "facet/search/radius_grid.hpp"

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

/// The nearest other points of every point (up to kTableRow) within a radius, from one grid search
/// (search::KNearestWithinRadius): the first neighbourhood of each query and, while they reach,
/// its larger sizes and counts within r*. A query with fewer than k0 in its row is searched in the
/// tree instead. The rows' order is the tree search's key order ((squared distance bits, cloud
/// index)), so results are the same with or without the table.
struct FirstNeighbors {
  search::NeighborTable table;  ///< empty: no table, every search in the tree
  /// The gathers within r* (Neighborhood::CountWithin) that need few rows of its cells; empty: the tree
  std::optional<search::RadiusGrid> grid;
  std::size_t min_row = 0;      ///< rows shorter than this (k0) are not used
  /// [m²] a row that is not full holds every point with a squared distance <= this
  float complete_squared = -1.0f;
  struct Row {
    const std::uint32_t* indices = nullptr;  ///< nullptr: not usable
    std::size_t size = 0;
    float complete_squared = -1.0f;  ///< see Neighborhood::ResetFromRow
  };
  Row RowOf(std::size_t i) const {
    if (table.k == 0) return {};
    const std::uint32_t* row = table.neighbors.data() + i * table.k;
    if (row[table.k - 1] != search::kNoNeighbor) return {row, table.k, -1.0f};
    const auto size = static_cast<std::size_t>(std::find(row, row + table.k, search::kNoNeighbor) - row);
    if (size < min_row) return {};
    return {row, size, complete_squared};
  }
};

/// [points] other points per table row at most (search::NeighborTableConfig allows 64): rows serve
/// the first k0 + 1 and the sizes and counts within r* they reach. (Speed only; measured on Oakland
/// in docs/classification.md, round 7: 31 cost fewer instructions than 15 and 63.)
constexpr std::size_t kTableRow = 31;

/// [-] quantile of the sampled k0-th neighbour distances taken as the table's radius: rows of
/// points farther apart fall back to the tree. (Speed only: the results do not depend on it.)
constexpr double kTableRadiusQuantile = 0.5;
/// [queries] sampled for that quantile (evenly strided over the queries' leaf order).
constexpr std::size_t kTableRadiusSample = 1024;

/// [-] the cell side of the grid for the gathers within r* (search::RadiusGrid), in table cells
/// (the table's side is chosen for ~12 points per cell at its radius; gathers reach ~4× as many
/// points). Speed only: measured on Oakland in docs/classification.md, round 8 (1, 1.5, 2, 2.5, 3:
/// 2 cost the fewest instructions).
constexpr double kGatherCellPerTableCell = 2.0;
/// [rows] of grid cells a gather may scan (a 6×6 square of rows, each a key range); gathers that
/// need more (sparse places, r* far beyond the density) go to the tree, which prunes a capped
/// gather better than a cube of cells. Speed only (round 8: 9–100 measured, 25–49 within 0.3 %).
constexpr std::size_t kGatherRows = 36;

/// The table for the first searches, or none where it cannot pay: it searches every valid point
/// of the cloud, so it is built only when at least half of them are queried, and only for k0 <=
/// kTableRow and k0 < k_threshold. Its radius is a density estimate: the median distance to the k0-th
/// nearest other point over a strided sample of the queries (tree searches).
FirstNeighbors BuildFirstNeighbors(const PointCloud& cloud, const detail::NeighborSearch& index,
                                   const std::vector<std::size_t>& queries,
                                   const std::vector<std::size_t>& order, const ScaleSelectionConfig& c) {
  FirstNeighbors first;
  const std::size_t k = c.k0;
  // Row + self never more than the neighbourhood's cap (k_threshold, the indexed points).
  const std::size_t row = std::min<std::size_t>({kTableRow, c.k_threshold - 1, index.size() - 1});
  if (index.size() <= k || row < k || 2 * queries.size() < index.size()) return first;
  if (cloud.size() >= std::numeric_limits<std::uint32_t>::max()) return first;  // beyond the table's indices
  std::vector<float> kth;
  std::vector<detail::NeighborKey> nn;
  const std::size_t stride = std::max<std::size_t>(1, order.size() / kTableRadiusSample);
  for (std::size_t t = stride / 2; t < order.size(); t += stride) {
    const std::size_t q = queries[order[t]];
    if (!cloud.IsValid(q)) continue;
    index.Nearest(cloud.points[q], k + 1, std::numeric_limits<float>::infinity(), nn);
    if (nn.size() == k + 1) kth.push_back(detail::KeySquared(nn.back()));
  }
  if (kth.empty()) return first;
  const auto at =
      kth.begin() + static_cast<std::ptrdiff_t>(kTableRadiusQuantile * static_cast<double>(kth.size() - 1));
  std::nth_element(kth.begin(), at, kth.end());
  const float radius = std::sqrt(*at) * (1.0f + 1e-6f);          // rows hold the points strictly within it
  if (!(radius > 0.0f) || !std::isfinite(radius)) return first;  // duplicates everywhere: the tree
  search::NeighborTableConfig table_config;
  table_config.k = row;
  table_config.radius_m = radius;
  first.table = search::KNearestWithinRadius(cloud, table_config);
  if (first.table.cell_size_m > 0.0f) first.grid.emplace(cloud, kGatherCellPerTableCell * first.table.cell_size_m);
  first.min_row = k;
  // The table keeps d² <= the largest float below radius² (strictly within the radius).
  first.complete_squared = std::nextafter(radius * radius, 0.0f);
  return first;
}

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

PointScale SelectOne(const PointCloud& cloud, detail::Neighborhood& hood, std::size_t index,
                     const ScaleSelectionConfig& c, const FirstNeighbors& first,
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

/// Positions into `queries`, sorted (stably) by the leaf rank of their point; points outside the
/// index (invalid) last. A counting sort: O(cloud size + queries).
std::vector<std::size_t> LeafOrder(const detail::NeighborSearch& index, std::size_t cloud_size,
                                   const std::vector<std::size_t>& queries) {
  const std::vector<std::uint32_t> leaf = index.LeafOrder();
  std::vector<std::size_t> rank(cloud_size, leaf.size());
  for (std::size_t i = 0; i < leaf.size(); ++i) rank[leaf[i]] = i;
  std::vector<std::size_t> start(leaf.size() + 2, 0);
  for (std::size_t q : queries) ++start[rank[q] + 1];
  for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<std::size_t> order(queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q) order[start[rank[queries[q]]]++] = q;
  return order;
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
  for (std::size_t q : order) {
    const bool last = q + 1 == queries.size();
    if (last && k_history != nullptr) k_history->clear();
    r.points[q] = SelectOne(cloud, hood, queries[q], config, first, last ? k_history : nullptr);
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
