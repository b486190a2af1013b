#pragma once
/// \file Seed 003 §4: model refinement. Neighbouring planes with the same label are merged, then
///   E = Σ_planes Σ_points (n·x + d)² + w Σ_constraints c²
/// is minimised over every labelled plane in spherical coordinates (α, β, d): the normal is
/// n = cos β (cos α n0 + sin α u0) + sin β v0 around its starting normal n0 (u0, v0 ⟂ n0, so
/// the start is far from the poles), and d is the offset from the plane's centroid c
/// (n·(x − c) + d), i.e. Hessian d_H = d − n·c. The point term is evaluated exactly from each
/// plane's scatter matrix S (Σ (n·(x − c) + d)² = nᵀ S n + N d²), so every point counts at
/// O(planes) per evaluation. Constraints come from the labelling: a labelled pair observed
/// parallel gives c = |n_i × n_j| (sin of the angle error; both ways: antiparallel is parallel),
/// observed orthogonal gives c = n_i · n_j (sin of the error to 90°). w = constraint_weight · N
/// with N the points of the labelled planes. Optimizers: Powell's method (NLopt LN_PRAXIS), the
/// downhill simplex (NLopt LN_NELDERMEAD), Levenberg–Marquardt (Ceres, analytic Jacobians).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/plane.hpp"
#include "facet/semantic/relations.hpp"

namespace facet::semantic {

/// Moments of a plane's points and its label.
struct ModelPlane {
  Plane plane;
  std::size_t label = 0;                               ///< label id (Knowledge::WildcardId() = wildcard)
  std::size_t points = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();   ///< Σ (x − c)(x − c)ᵀ [m²]
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();  ///< AABB [m]
  std::vector<std::size_t> members;                    ///< input plane indices merged into this one
};

/// A plane from its points (≥ 3) and label; the normal keeps the side of `plane` when given.
ModelPlane DescribeModelPlane(const std::vector<Eigen::Vector3d>& points, std::size_t label,
                              const Plane& orientation_hint);

enum class Optimizer : std::uint8_t { kPowell, kSimplex, kLevenbergMarquardt };
/// "powell", "simplex", "lm".
std::string ToString(Optimizer o);

struct MergeConfig {
  double angle_deg = 5.0;     ///< [deg] normals at most this far apart
  double distance_m = 0.08;   ///< [m] each centroid at most this far from the other plane
  double gap_m = 0.5;         ///< [m] bounding boxes at most this far apart (neighbours)
};

struct RefineConfig {
  Optimizer optimizer = Optimizer::kLevenbergMarquardt;
  MergeConfig merge;
  RelationConfig relations;          ///< angle_tol_deg decides which pairs are constrained
  double constraint_weight = 100.0;  ///< [m²/point] w = constraint_weight · N
  std::size_t max_evaluations = 20000;  ///< energy evaluations (NLopt) / LM iterations (Ceres)
  double relative_tolerance = 1e-12;    ///< stop when E changes by less than this fraction
  std::size_t wildcard_id = 4;          ///< label id of the wildcard (not refined, not merged)
};
/// Throws std::invalid_argument naming the field.
void Validate(const RefineConfig& config);

/// Merges neighbouring planes with the same (non-wildcard) label, repeatedly, largest first.
std::vector<ModelPlane> MergeSameLabel(const std::vector<ModelPlane>& planes, const MergeConfig& config,
                                       std::size_t wildcard_id);

struct PlaneConstraint {
  std::size_t i = 0, j = 0;                 ///< plane indices, i < j
  Relation kind = Relation::kParallel;      ///< kParallel or kOrthogonal
};
/// Parallel/orthogonal constraints between the labelled planes (observed with relations.angle_tol_deg).
std::vector<PlaneConstraint> FindConstraints(const std::vector<ModelPlane>& planes, const RefineConfig& config);

enum class RefineStatus : std::uint8_t {
  kOk,
  kNothingToRefine,  ///< no labelled plane
  kNoConstraints,    ///< planes refitted, but no pair is constrained
  kFailed,           ///< the optimizer reported an error (planes unchanged)
};
std::string ToString(RefineStatus s);

struct RefineResult {
  RefineStatus status = RefineStatus::kOk;
  std::vector<ModelPlane> planes;           ///< merged and refined
  std::vector<PlaneConstraint> constraints;
  double energy_before = 0.0, energy_after = 0.0;  ///< E
  double point_term_before = 0.0, point_term_after = 0.0;  ///< Σ (n·x + d)² [m²]
  double rms_before_m = 0.0, rms_after_m = 0.0;    ///< point-to-plane RMS of the labelled planes
  double max_violation_before_deg = 0.0, max_violation_after_deg = 0.0;  ///< worst constraint
  std::size_t evaluations = 0;                     ///< energy evaluations (LM: residual evaluations)
  std::size_t merged_away = 0;                     ///< planes removed by merging
};

/// Merge + FindConstraints + minimise E with config.optimizer.
RefineResult RefineModel(const std::vector<ModelPlane>& planes, const RefineConfig& config);

/// The angle error of a constraint [deg] (parallel: to 0° or 180°; orthogonal: to 90°).
double ViolationDeg(const Plane& a, const Plane& b, Relation kind);

/// Rotation (about the origin) that turns the largest horizontal labelled plane's normal onto
/// `up` and the largest vertical one's onto the world axis most orthogonal to `up`. Identity when
/// either is missing.
Eigen::Matrix3d AxisAlignment(const std::vector<ModelPlane>& planes, const Eigen::Vector3d& up, double orientation_tol_deg,
                              std::size_t wildcard_id);
/// The planes (normal, d, centroid, scatter, box) rotated by `rotation` about the origin.
std::vector<ModelPlane> Rotate(const std::vector<ModelPlane>& planes, const Eigen::Matrix3d& rotation);

}  // namespace facet::semantic
