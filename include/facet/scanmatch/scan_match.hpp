#pragma once
/// \file Alignment of a scan's pose (x, y, θ) on a likelihood field (seed 001 §2.2). The score is
/// E = Σ_i F(T_world_robot · p_i), F the field. Two methods on the same field:
/// - kGradientAscent: eq. 1 of seed 001, (x, y, θ) ← (x, y, θ) + η ∂E/∂(x, y, θ), the paper's
///   method; η adapts (×1.2 after a gain, halved and retried after a loss), and θ is scaled by
///   the points' RMS radius so that one η suits translation and rotation.
///   With a prior (MatchConfig), E also holds −½ of the prior's squared residuals.
/// - kLevenbergMarquardt: residuals r_i = 1 − F(T p_i), Gauss–Newton normal equations damped by
///   λ·diag(H) (Levenberg–Marquardt), λ divided by 10 after a gain and multiplied by 10 after a
///   loss.
/// Both run coarse to fine over a FieldPyramid (level count 1 is the paper's single grid).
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
  double min_step_m = 1e-4;         ///< [m], > 0, stop when a step moves points less than this
  double lambda = 1e-3;             ///< [-], >= 0, Levenberg–Marquardt initial damping
  /// Motion prior: the start pose weighs in as residuals Δx/σ, Δy/σ, Δθ/σθ next to the points'
  /// 1 − F (both methods), so that a degenerate scene (a straight corridor) keeps the prior
  /// along its free direction. 0 switches the prior off.
  double prior_sigma_m = 0.0;       ///< [m], >= 0
  double prior_sigma_rad = 0.0;     ///< [rad], >= 0
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const MatchConfig& config);

enum class MatchStatus { kConverged, kMaxIterations, kNoPoints, kNoField };

struct MatchResult {
  MatchStatus status = MatchStatus::kNoPoints;
  Pose2 T_world_robot;      ///< the aligned pose (the initial one unless converged / kMaxIterations)
  int iterations = 0;       ///< over all levels
  double score = 0.0;       ///< mean field value of the points at the result on the finest level, [0, 1]
  bool ok() const { return status == MatchStatus::kConverged || status == MatchStatus::kMaxIterations; }
};

/// Aligns `points_robot` (robot frame) on `pyramid` starting from `initial` (world ← robot).
MatchResult MatchScan(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& points_robot,
                      const Pose2& initial, const MatchConfig& config = {});

/// Mean field value of the points placed with T_world_robot.
double MeanScore(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points_robot,
                 const Pose2& T_world_robot);

}  // namespace facet::scanmatch
