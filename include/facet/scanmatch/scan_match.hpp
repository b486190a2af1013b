#pragma once
/// \file Alignment of a scan's pose (x, y, θ) on a likelihood field (seed 001 §2.2). The score is
/// E = Σ_i F(T_world_robot · p_i), F the field. Two methods on the same field:
/// - kGradientAscent: eq. 1 of seed 001, (x, y, θ) ← (x, y, θ) + η ∂E/∂(x, y, θ), the paper's
///   method; η adapts (×1.2 after a gain, halved and retried after a loss), and θ is scaled by
///   the points' RMS radius so that one η suits translation and rotation.
///   With a prior, E also holds −½ of the prior's squared (Mahalanobis) residual.
/// - kLevenbergMarquardt: residuals r_i = 1 − F(T p_i), Gauss–Newton normal equations damped by
///   λ·diag(H) (Levenberg–Marquardt), λ divided by 10 after a gain and multiplied by 10 after a
///   loss.
/// Both run coarse to fine over a FieldPyramid (level count 1 is the paper's single grid).
///
/// With a motion prior the result is a MAP estimate: the points' squared residuals are weighted by
/// (n_eff/n) / (σ_r² + n_eff σ_s²): σ_r² = Σ r²/(n − 3) re-estimated at every accepted step (the
/// match's own noise level); n_eff the number of runs of consecutive points in one finest cell
/// (points in one cell see the same map error, so they are not independent measurements); σ_s =
/// shared_sigma_m in residual units, an error common to all points (the local map's own pose
/// and grid errors), which more points do not average away. The prior weighs in by its
/// information matrix. The same weighting of JᵀJ gives MatchResult::information.
#include <Eigen/Core>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/scanmatch/likelihood_field.hpp"

namespace facet::scanmatch {

enum class MatchMethod { kGradientAscent, kLevenbergMarquardt };

struct MatchConfig {
  MatchMethod method = MatchMethod::kLevenbergMarquardt;
  int max_iterations = 30;          ///< [-], >= 1, per pyramid level
  double step_m = 0.05;             ///< [m], > 0, gradient ascent: initial step length
  double min_step_m = 1e-4;         ///< [m], > 0, stop when a step moves points less than this (level k: 2^k ×)
  double lambda = 1e-3;             ///< [-], >= 0, Levenberg–Marquardt initial damping
  /// A fixed diagonal motion prior (σ per axis) for MatchScan without a MotionPrior: the start
  /// pose weighs in as residuals Δx/σ, Δy/σ, Δθ/σθ, so that a degenerate scene (a straight
  /// corridor) keeps the prior along its free direction. 0 switches the prior off. Mapping uses
  /// the odometry noise model instead (MappingConfig::motion).
  double prior_sigma_m = 0.0;       ///< [m], >= 0
  double prior_sigma_rad = 0.0;     ///< [rad], >= 0
  /// [m], >= 0: error shared by all points of a match (see the file comment); it bounds the
  /// match's information to about 1/σ² per constrained direction. Matters only with a prior.
  /// Measured with noisy odometry (10 m errors, freiburg-079 / intel / seattle): 0 (points
  /// independent) 0.081 / 0.074 / 0.079 m; 0.01 → 0.062 / 0.071 / 0.070 m; 0.029 (the
  /// 10 cm grid's quantization, cell/√12) 0.061 / 0.094 / 0.099 m.
  double shared_sigma_m = 0.01;
  /// [-], >= 0: with a full-rank prior, levels coarser than needed are skipped: the match starts
  /// on the finest level whose fall-off (max_distance_m) covers this many σ of the prior's
  /// largest point displacement. 0: always all levels.
  double prior_levels_sigma = 3.0;
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const MatchConfig& config);

enum class MatchStatus { kConverged, kMaxIterations, kNoPoints, kNoField };

struct MatchResult {
  MatchStatus status = MatchStatus::kNoPoints;
  Pose2 T_world_robot;      ///< the aligned pose (the initial one unless converged / kMaxIterations)
  int iterations = 0;       ///< over all levels
  double score = 0.0;       ///< mean field value of the points at the result on the finest level, [0, 1]
  /// Information (inverse covariance) of (x, y, θ) from the points alone at the result on the
  /// finest level: (n_eff/n) JᵀJ/σ_r² (see the file comment); zero unless ok().
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  bool ok() const { return status == MatchStatus::kConverged || status == MatchStatus::kMaxIterations; }
};

/// Aligns `points_robot` (robot frame) on `pyramid` starting from `initial` (world ← robot),
/// with config's diagonal prior (if any) centred on `initial`.
MatchResult MatchScan(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& points_robot,
                      const Pose2& initial, const MatchConfig& config = {});

/// A Gaussian motion prior on (x, y, θ) in the world frame: its mean and information matrix
/// (inverse covariance; symmetric, positive semi-definite, [1/m², 1/(m rad), 1/rad²]).
struct MotionPrior {
  Pose2 pose;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
};

/// The MAP pose under `prior`, started from prior.pose; config's prior sigmas are ignored.
MatchResult MatchScan(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& points_robot,
                      const MotionPrior& prior, const MatchConfig& config = {});

/// Mean field value of the points placed with T_world_robot.
double MeanScore(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points_robot,
                 const Pose2& T_world_robot);

}  // namespace facet::scanmatch
