#pragma once
/// \file Per-point support size by the Mitra–Nguyen bound on the normal's angular error
/// (seed 002 §3.1.5, eq. 18), iterated with the damped IIR update of eq. 20.
///
/// For each query point: start with k = k0 nearest neighbours; at every iteration fit the TLS
/// plane of the k nearest points, estimate the density ρ = k / (π r²) (r: distance to the k-th
/// neighbour) and the curvature κ = 2 d / μ² (d: distance of the point to the plane, μ: mean
/// distance to the neighbours), compute the optimal radius r* of eq. 18 with σn from the noise
/// model, count the points within r* (k*), and damp: k ← γ k* + (1 − γ) k (eq. 20). Stops when k
/// no longer changes or after max_count iterations; k stays in [k_min, k_threshold].
///
/// Degenerate neighbourhoods are a per-point status, not an error: an invalid (NaN) point, fewer
/// than k_min valid neighbours, all neighbours at the same position, or collinear neighbours (the
/// normal is undefined, the eigenvalues are still reported).
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "facet/classify/noise_model.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::classify {

struct ScaleSelectionConfig {
  double d1 = 1.0;                  ///< [-], > 0: constant of the noise term of eq. 18
  double d2 = 4.0;                  ///< [-], >= 0: constant of the σn² term of eq. 18
  std::uint32_t k0 = 15;            ///< [points], in [k_min, k_threshold]: initial neighbourhood size
  double epsilon = 0.1;             ///< [-], in (0, 1): probability bound ε of eq. 18
  std::uint32_t k_threshold = 300;  ///< [points], >= k_min: largest neighbourhood
  std::uint32_t max_count = 10;     ///< [iterations], >= 1 (seed 002: 10, 20 for sparse aerial data)
  double gamma = 0.5;               ///< [-], in (0, 1]: weight of the new k in eq. 20 (1 = undamped)
  std::uint32_t k_min = 6;          ///< [points], >= 3: smallest neighbourhood (ours, not the paper's)
  /// Start a query's iteration (eq. 20) from the chosen k of the query processed before it instead
  /// of k0, when that point lies no farther than the query's (k0 + 1)-th nearest and its iteration
  /// ended with a k (converged or max_iterations); the start is limited to the neighbours the
  /// first search fetched (k0 + 1, or a grid table row of up to 32), so it costs no search.
  /// Queries are processed in the search tree's leaf order, so the previous one is usually a
  /// spatial neighbour, with a similar density and curvature: the damped update has less far to
  /// go. Ours, not the paper's; speed only, not the same results: a point's scale then depends on
  /// which other points are queried (deterministic for a given cloud and set of queries, in any
  /// order of a list without repeats). Measured on Oakland in docs/classification.md ("Scale
  /// iterations, round 9"). false: the paper's cold start at k0, each point independent of the
  /// other queries. The grid path (GridSelectScales) ignores it.
  bool warm_start = false;
  /// [m], >= 0: range used for σn when > 0; when 0, the range is the distance from the cloud's
  /// sensor origin (sensor_pose), which only means something for clouds in the sensor's frame.
  double assumed_range_m = 0.0;
  RangeNoiseConfig noise;
};
/// Throws std::invalid_argument naming the field.
void Validate(const ScaleSelectionConfig& config);

enum class ScaleStatus : std::uint8_t {
  kConverged = 0,        ///< k stopped changing
  kMaxIterations = 1,    ///< stopped after max_count iterations; the last k is used
  kCollinear = 2,        ///< neighbours on a line: eigenvalues valid, normal NaN
  kTooFewNeighbors = 3,  ///< fewer than k_min valid points around (including itself)
  kDuplicates = 4,       ///< every neighbour at the query's position
  kInvalidPoint = 5,     ///< the query point has a NaN coordinate
};
std::string ToString(ScaleStatus status);
/// True when the eigenvalues (and so the features) are defined.
inline bool HasEigenvalues(ScaleStatus s) { return s <= ScaleStatus::kCollinear; }

/// The chosen scale at one point.
struct PointScale {
  ScaleStatus status = ScaleStatus::kInvalidPoint;
  std::uint32_t k = 0;    ///< [points] neighbourhood size at the chosen scale
  float radius_m = 0.0f;  ///< [m] distance to the k-th neighbour
  std::uint32_t iterations = 0;
  Eigen::Vector3f normal = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< ascending λ1 ≤ λ2 ≤ λ3 [m²]
};

struct ScaleSelectionResult {
  std::vector<PointScale> points;  ///< one per query, in query order
  std::size_t converged = 0;       ///< points with kConverged
  std::size_t degenerate = 0;      ///< points without eigenvalues
};

/// Scale selection at `queries` (indices into `cloud`). Normals are turned towards the sensor
/// origin. `k_history`, when given, receives the k of every iteration of the LAST query (for
/// inspecting convergence). Neighbours are the exact k nearest, ties broken by the lower cloud
/// index; the search structure is built inside, once per call (O(n log n) over the
/// whole cloud: pass many queries per call, not one). Throws std::invalid_argument for a
/// bad config or a query out of range.
ScaleSelectionResult SelectScales(const PointCloud& cloud, const std::vector<std::size_t>& queries,
                                  const ScaleSelectionConfig& config,
                                  std::vector<double>* k_history = nullptr);
/// Every point of the cloud.
ScaleSelectionResult SelectScales(const PointCloud& cloud, const ScaleSelectionConfig& config);

/// Optimal support radius of eq. 18 [m]: r = ((1/κ)(d1 σn / √(ε ρ) + d2 σn²))^(1/3).
/// κ [1/m] > 0, ρ [points/m²] > 0, σn [m].
double OptimalRadius(double d1, double d2, double epsilon, double sigma_n, double density, double curvature);

}  // namespace facet::classify
