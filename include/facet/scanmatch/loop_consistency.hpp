#pragma once
/// \file Consistency of loop closures with each other (loop_closure.hpp, check 5): two closures
/// (j1 → i1) and (j2 → i2) whose ends lie close along the path predict the same relative pose
/// T_j1_i2 two ways — closure 1 then the chain i1 → i2, or the chain j1 → j2 then closure 2. A
/// closure that slid along a corridor with repeating structure (doors, pillars) disagrees with a
/// true one nearby by the slide, while the short chains between them are only centimetres
/// uncertain. The disagreement is gated by its Mahalanobis distance (first-order propagation of
/// each edge's covariance), so the test needs no metric threshold of its own.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "facet/core/pose.hpp"

namespace facet::scanmatch {

/// A relative pose and the covariance of its (x, y, θ) parameters, [m², m·rad, rad²].
struct UncertainPose2 {
  Pose2 T;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// a ∘ b with first-order propagation of both (independent) covariances.
UncertainPose2 Compose(const UncertainPose2& a, const UncertainPose2& b);
/// a⁻¹ with its covariance.
UncertainPose2 Invert(const UncertainPose2& a);

/// The noise model of the consecutive (chain) edges and of a loop edge: a chain step of path
/// length d has σ = sigma_m · √max(d, min_step_m) in x and y of its start frame and
/// sigma_rad · √max(d, min_step_m) in θ, independently; a loop edge loop_sigma_m / loop_sigma_rad.
struct EdgeNoise {
  double sigma_m = 0.025;       ///< [m/√m]
  double sigma_rad = 0.01;      ///< [rad/√m]
  double min_step_m = 0.05;     ///< [m]
  double loop_sigma_m = 0.025;  ///< [m]
  double loop_sigma_rad = 0.01; ///< [rad]
};

/// T_a_b of `poses` (world ← robot) along the chain of consecutive scans from a to b (either
/// order), its covariance the chain steps' noise; `travel` is the path length at each scan.
UncertainPose2 ChainBetween(const std::vector<Pose2>& poses, const std::vector<double>& travel, std::size_t a,
                            std::size_t b, const EdgeNoise& noise);

struct ClosureMeasurement {
  std::size_t from = 0, to = 0;  ///< scan indices j, i
  Pose2 T_from_to;               ///< the closing match's T_j_i
  double sigma_scale = 1.0;      ///< [-], its σ over EdgeNoise's loop σ
};

/// Squared Mahalanobis distance (3 dof) between the two predictions of T_j1_i2 described in the
/// file comment, at the current estimates `poses`.
double PairDisagreementChi2(const ClosureMeasurement& c1, const ClosureMeasurement& c2,
                            const std::vector<Pose2>& poses, const std::vector<double>& travel,
                            const EdgeNoise& noise);

}  // namespace facet::scanmatch
