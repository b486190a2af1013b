#pragma once
/// \file Frame-to-frame odometry of a range camera from image features (seed 004 §3.2, §3.6):
/// keypoints and descriptors on the amplitude image, ratio-test matches between the two frames,
/// each match lifted to 3D through the organized range image; a RANSAC over the 3-DOF translation
/// (one match per hypothesis, 100 iterations, 1 cm tolerance as in the paper), then a 6-DOF
/// least-squares fit with unit quaternions (Horn) on its inliers, re-gathered until the set is
/// stable; a covariance of the 6-DOF fit for chaining poses (seed 004 fig. 7), and an optional ICP
/// refinement on the depth. OpenCV does the image part and stays out of this header.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"
#include "facet/registration/icp.hpp"

namespace facet::registration {

enum class FeatureDetector : std::uint8_t {
  kOrb,    ///< FAST corners, rotated BRIEF (binary, Hamming)
  kAkaze,  ///< nonlinear scale space, M-LDB (binary, Hamming)
  kSift,   ///< difference of Gaussians, 128 floats (L2)
};
/// "orb", "akaze", "sift".
std::string ToString(FeatureDetector detector);
/// The detector of that name; std::invalid_argument naming the value otherwise.
FeatureDetector FeatureDetectorFromString(const std::string& name);

/// 3-DOF translation-only hypotheses (the paper: rotations between frames are small) or 3-point
/// rigid hypotheses (Horn on 3 matches), for motions whose rotation moves points by more than the
/// tolerance across the view.
enum class RansacModel : std::uint8_t { kTranslation, kRigid };

struct FeatureOdometryConfig {
  /// ORB: on the real SR4000 frames it gave 5–8× the matches of SIFT/AKAZE and the smallest
  /// errors (docs/registration.md).
  FeatureDetector detector = FeatureDetector::kOrb;
  std::size_t max_features = 1000;  ///< [keypoints], >= 8: strongest kept per image
  double ratio = 0.8;               ///< [-], (0, 1]: best / second-best descriptor distance (Lowe's ratio test)
  /// [-], (0, 1): amplitudes are scaled to 8 bits with this quantile of the valid pixels as white
  /// (ToF amplitude falls with 1/r²; a few bright near pixels would otherwise leave the rest black).
  double white_quantile = 0.99;
  /// [pixels], >= 0: keypoints this close to an invalid pixel or the border are dropped (their
  /// range is a flying pixel or unknown).
  int invalid_margin_px = 2;
  /// [pixels], 0..5: a keypoint's 3D point is the mean of the (2r+1)² window around it, over the
  /// points within depth_tolerance_m of the window's median range; a window where fewer than half
  /// agree (a depth edge) drops the keypoint. Averaging 9 pixels cuts the range noise by ~3×.
  int lift_radius_px = 1;
  double depth_tolerance_m = 0.1;  ///< [m], > 0
  RansacModel model = RansacModel::kTranslation;
  /// With kTranslation: the rigid model is tried too and the larger consensus (after the 6-DOF
  /// refit) wins: a turn of 4.6° between frames moves points 2 m away by 16 cm, beyond any
  /// translation-only gate.
  bool try_rigid = true;
  std::size_t ransac_iterations = 100;  ///< [-], >= 1 (seed 004: 100)
  double ransac_tolerance_m = 0.01;     ///< [m], > 0 (seed 004: 1 cm)
  /// [-], >= 0: a match is an inlier within max(ransac_tolerance_m, this × its own noise), the
  /// noise being √(σ_p² + σ_q²) of its two lifted points (window spread / √n). 0 = the paper's
  /// fixed tolerance. The paper's 1 cm fits its CamCube; the real SR4000 frames here differ by a
  /// median 5 cm per pixel between two frames of a static camera.
  double noise_gate_sigmas = 3.0;
  std::size_t refit_rounds = 5;         ///< [-], >= 1: Horn fit / re-gather inliers rounds
  std::size_t min_inliers = 8;          ///< [matches], >= 3: fewer and the result is not trusted
  /// [-], >= 0: the fit is degenerate when Horn's eigen gap is below this (inliers on a line).
  double min_eigen_gap = 1e-3;
  std::uint64_t seed = 1;  ///< RANSAC sampling (std::mt19937_64): equal inputs, equal results
  bool refine_icp = false; ///< then ICP on the full depth, started from the feature pose
  IcpConfig icp;           ///< used when refine_icp
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const FeatureOdometryConfig& config);

enum class FeatureStatus : std::uint8_t {
  kConverged,       ///< enough inliers and a well-posed fit
  kNotOrganized,    ///< a frame is not an organized range image with an amplitude (intensity) image
  kTooFewFeatures,  ///< fewer than min_inliers matches with a valid 3D point
  kTooFewInliers,   ///< RANSAC consensus below min_inliers
  kDegenerate,      ///< the inliers leave the rotation free (on a line)
};
/// "converged", "not_organized", "too_few_features", "too_few_inliers", "degenerate".
std::string ToString(FeatureStatus status);

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct FeatureResult {
  Pose3 T_target_source;  ///< maps source points into the target frame
  bool converged = false; ///< status == kConverged
  FeatureStatus status = FeatureStatus::kTooFewFeatures;
  std::string reason;     ///< one line for a person when not converged
  std::size_t source_keypoints = 0, target_keypoints = 0;
  std::size_t matches = 0;     ///< after the ratio test
  std::size_t matches_3d = 0;  ///< of those, both ends with a valid 3D point
  std::size_t ransac_inliers = 0;  ///< consensus of the best RANSAC hypothesis
  std::size_t inliers = 0;         ///< final set of the 6-DOF fit
  /// [pixels], 0..5: a keypoint's 3D point is the mean of the (2r+1)² window around it, over the
  /// points within depth_tolerance_m of the window's median range; a window where fewer than half
  /// agree (a depth edge) drops the keypoint. Averaging 9 pixels cuts the range noise by ~3×.
  int lift_radius_px = 1;
  double depth_tolerance_m = 0.1;  ///< [m], > 0
  RansacModel model = RansacModel::kTranslation;  ///< the model whose consensus was used
  double rmse_m = 0.0;  ///< RMS of ‖T·p − q‖ over the inliers [m]
  /// Covariance of T_target_source for a left perturbation T = exp(δ)·T̂, δ = (translation [m],
  /// rotation [rad]), from the inliers' residual variance and the fit's Jacobian (zero when not
  /// converged).
  Matrix6d covariance = Matrix6d::Zero();
  /// With refine_icp (after a converged feature fit): ICP's result. T_target_source is ICP's
  /// pose when icp.converged, else the feature pose is kept (and `reason` says so).
  IcpResult icp;
  bool refined = false;  ///< T_target_source came from the ICP refinement
};

/// Aligns `source` onto `target`, both organized range images with `intensity` (amplitude) in
/// the same camera. `initial` (T_target_source, e.g. the previous motion) rotates the source
/// points before the translation RANSAC; identity as in the paper.
FeatureResult AlignFeatures(const PointCloud& source, const PointCloud& target, const Pose3& initial = {},
                            const FeatureOdometryConfig& config = {});

/// A chained pose with its covariance (left perturbation, translation then rotation).
struct PoseWithCovariance {
  Pose3 pose;
  Matrix6d covariance = Matrix6d::Zero();
};
/// T_w_b = T_w_a · T_a_b with first-order propagation: Σ_b = Σ_a + Ad(T_w_a) Σ_ab Ad(T_w_a)ᵀ, so
/// every later pose of a chain carries a larger error ellipse (seed 004 fig. 7).
PoseWithCovariance Compose(const PoseWithCovariance& T_w_a, const PoseWithCovariance& T_a_b);

}  // namespace facet::registration
