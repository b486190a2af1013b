// Seed 004 §3.6: matches lifted to 3D, 3-DOF translation RANSAC, 6-DOF Horn refit on the
// inliers, covariance of the fit, optional ICP refinement.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "facet/core/validate.hpp"
#include "facet/registration/features.hpp"
#include "facet/registration/horn.hpp"
#include "feature_matching.hpp"

namespace facet::registration {
namespace {

// The point under a keypoint: the mean of the valid points of the (2r+1)² window around its
// nearest pixel whose range is within depth_tolerance_m of the window's median range; none when
// fewer than half the window agrees (a depth edge: the keypoint's amplitude edge is a jump in
// range, and its pixel may be a flying pixel between the two surfaces).
// `sigma` is the standard error of that mean along the range: the kept ranges' spread / √kept.
bool LiftKeypoint(const PointCloud& c, float u, float v, const FeatureOdometryConfig& config, Eigen::Vector3d& p,
                  double& sigma) {
  const long iu = std::lround(u), iv = std::lround(v), r = config.lift_radius_px;
  std::vector<Eigen::Vector3d> window;
  std::vector<double> ranges;
  for (long y = iv - r; y <= iv + r; ++y)
    for (long x = iu - r; x <= iu + r; ++x) {
      if (x < 0 || y < 0 || x >= static_cast<long>(c.width) || y >= static_cast<long>(c.height)) continue;
      const std::size_t i = c.Index(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y));
      if (!c.IsValid(i)) continue;
      window.push_back(c.points[i].cast<double>());
      ranges.push_back(window.back().norm());
    }
  const std::size_t side = static_cast<std::size_t>(2 * r + 1), need = (side * side + 1) / 2;
  if (window.size() < need) return false;
  std::vector<double> sorted = ranges;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double range_sum = 0.0, range_sq = 0.0;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < window.size(); ++k)
    if (std::abs(ranges[k] - median) <= config.depth_tolerance_m) {
      sum += window[k];
      range_sum += ranges[k];
      range_sq += ranges[k] * ranges[k];
      ++kept;
    }
  if (kept < need) return false;
  const double n = static_cast<double>(kept);
  p = sum / n;
  const double variance = kept > 1 ? std::max(0.0, (range_sq - range_sum * range_sum / n) / (n - 1.0)) : 0.0;
  sigma = std::sqrt(variance / n);
  return true;
}

struct Matches3d {
  std::vector<Eigen::Vector3d> source, target;
  /// Per match: the inlier gate max(ransac_tolerance_m, noise_gate_sigmas · √(σ_p² + σ_q²)) [m].
  std::vector<double> gate;
  std::vector<double> weight;  ///< 1 / gate²: the Horn fit trusts the quieter matches more
};

// Matches whose either end cannot be lifted are dropped.
Matches3d Lift(const std::vector<detail::PixelMatch>& matches, const PointCloud& source, const PointCloud& target,
               const FeatureOdometryConfig& config) {
  Matches3d m;
  for (const detail::PixelMatch& x : matches) {
    Eigen::Vector3d p, q;
    double sp = 0.0, sq = 0.0;
    if (!LiftKeypoint(source, x.source_u, x.source_v, config, p, sp) ||
        !LiftKeypoint(target, x.target_u, x.target_v, config, q, sq))
      continue;
    m.source.push_back(p);
    m.target.push_back(q);
    m.gate.push_back(std::max(config.ransac_tolerance_m, config.noise_gate_sigmas * std::hypot(sp, sq)));
    m.weight.push_back(1.0 / (m.gate.back() * m.gate.back()));
  }
  return m;
}

std::vector<std::size_t> InliersOf(const Pose3& T, const Matches3d& m) {
  std::vector<std::size_t> in;
  for (std::size_t i = 0; i < m.source.size(); ++i)
    if ((T * m.source[i] - m.target[i]).norm() < m.gate[i]) in.push_back(i);
  return in;
}

// Best hypothesis: most inliers, ties to the smaller residual sum.
struct Consensus {
  Pose3 T;
  std::vector<std::size_t> inliers;
  double residual = 0.0;
};
bool Better(const Consensus& a, const Consensus& b) {
  return a.inliers.size() > b.inliers.size() || (a.inliers.size() == b.inliers.size() && a.residual < b.residual);
}
Consensus Score(const Pose3& T, const Matches3d& m) {
  Consensus c{T, InliersOf(T, m), 0.0};
  for (std::size_t i : c.inliers) c.residual += (T * m.source[i] - m.target[i]).norm();
  return c;
}

Consensus RansacTranslation(const Matches3d& m, const Pose3& initial, const FeatureOdometryConfig& c,
                            std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, m.source.size() - 1);
  Consensus best;
  for (std::size_t it = 0; it < c.ransac_iterations; ++it) {
    const std::size_t i = pick(rng);
    const Pose3 T(initial.rotation, m.target[i] - initial.rotation * m.source[i]);
    Consensus k = Score(T, m);
    if (Better(k, best)) best = std::move(k);
  }
  return best;
}

Consensus RansacRigid(const Matches3d& m, const FeatureOdometryConfig& c, std::mt19937_64& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, m.source.size() - 1);
  Consensus best;
  for (std::size_t it = 0; it < c.ransac_iterations; ++it) {
    const std::size_t a = pick(rng), b = pick(rng), d = pick(rng);
    if (a == b || a == d || b == d) continue;
    const HornResult h = HornAlign({m.source[a], m.source[b], m.source[d]}, {m.target[a], m.target[b], m.target[d]});
    if (!h.valid || h.eigen_gap < c.min_eigen_gap) continue;
    Consensus k = Score(h.T_target_source, m);
    if (Better(k, best)) best = std::move(k);
  }
  return best;
}

struct Fit {
  Consensus consensus;
  double eigen_gap = 0.0;
  bool valid = false;
};

// Horn on the inliers, inliers re-gathered with the 6-DOF pose, until the set stops changing.
Fit Refit(Consensus start, const Matches3d& m, const FeatureOdometryConfig& c) {
  Fit f{std::move(start), 0.0, false};
  for (std::size_t round = 0; round < c.refit_rounds && f.consensus.inliers.size() >= 3; ++round) {
    std::vector<Eigen::Vector3d> p, q;
    std::vector<double> w;
    for (std::size_t i : f.consensus.inliers) {
      p.push_back(m.source[i]);
      q.push_back(m.target[i]);
      w.push_back(m.weight[i]);
    }
    const HornResult h = HornAlign(p, q, w);
    if (!h.valid) break;
    f.valid = true;
    f.eigen_gap = h.eigen_gap;
    Consensus next = Score(h.T_target_source, m);
    const bool same = next.inliers == f.consensus.inliers;
    if (next.inliers.size() < 3) {  // keep the fit on the previous set
      f.consensus.T = h.T_target_source;
      break;
    }
    f.consensus = std::move(next);
    if (same) break;
  }
  return f;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// σ²·(Σ w_i J_iᵀJ_i)⁻¹ with r_i = T·p_i − q_i, ∂r_i/∂δ = [I, −[T·p_i]×], σ² = Σ w_i‖r_i‖² / (3n − 6)
// (the weights' scale cancels); rmse is unweighted.
Matrix6d FitCovariance(const Pose3& T, const Matches3d& m, const std::vector<std::size_t>& inliers, double& rmse) {
  Matrix6d H = Matrix6d::Zero();
  double sq = 0.0, wsq = 0.0;
  for (std::size_t i : inliers) {
    const Eigen::Vector3d x = T * m.source[i];
    Eigen::Matrix<double, 3, 6> J;
    J << Eigen::Matrix3d::Identity(), -Skew(x);
    H += m.weight[i] * J.transpose() * J;
    sq += (x - m.target[i]).squaredNorm();
    wsq += m.weight[i] * (x - m.target[i]).squaredNorm();
  }
  const double n = static_cast<double>(inliers.size());
  rmse = n > 0 ? std::sqrt(sq / n) : 0.0;
  if (inliers.size() < 3) return Matrix6d::Zero();
  const double dof = 3.0 * n - 6.0;
  const double sigma2 = dof > 0 ? wsq / dof : wsq / n;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H);
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(5))) return Matrix6d::Zero();
  return sigma2 * (eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose());
}

bool HasAmplitudeImage(const PointCloud& c) {
  return c.organized() && c.width >= 8 && c.height >= 8 && c.intensity.size() == c.size() &&
         static_cast<std::size_t>(c.width) * c.height == c.size();
}

}  // namespace

std::string ToString(FeatureDetector detector) {
  switch (detector) {
    case FeatureDetector::kOrb: return "orb";
    case FeatureDetector::kAkaze: return "akaze";
    case FeatureDetector::kSift: return "sift";
  }
  return "?";
}

FeatureDetector FeatureDetectorFromString(const std::string& name) {
  for (FeatureDetector d : {FeatureDetector::kOrb, FeatureDetector::kAkaze, FeatureDetector::kSift})
    if (ToString(d) == name) return d;
  throw std::invalid_argument("feature detector must be orb, akaze or sift, got '" + name + "'");
}

std::string ToString(FeatureStatus status) {
  switch (status) {
    case FeatureStatus::kConverged: return "converged";
    case FeatureStatus::kNotOrganized: return "not_organized";
    case FeatureStatus::kTooFewFeatures: return "too_few_features";
    case FeatureStatus::kTooFewInliers: return "too_few_inliers";
    case FeatureStatus::kDegenerate: return "degenerate";
  }
  return "?";
}

void Validate(const FeatureOdometryConfig& c) {
  constexpr const char* kName = "FeatureOdometryConfig";
  RequireConfig(kName, c.max_features >= 8, "max_features", static_cast<double>(c.max_features), ">= 8");
  RequireConfig(kName, c.ratio > 0.0 && c.ratio <= 1.0, "ratio", c.ratio, "in (0, 1]");
  RequireConfig(kName, c.white_quantile > 0.0 && c.white_quantile < 1.0, "white_quantile", c.white_quantile,
                "in (0, 1)");
  RequireConfig(kName, c.invalid_margin_px >= 0 && c.invalid_margin_px <= 16, "invalid_margin_px",
                c.invalid_margin_px, "in 0..16");
  RequireConfig(kName, c.lift_radius_px >= 0 && c.lift_radius_px <= 5, "lift_radius_px", c.lift_radius_px, "in 0..5");
  RequireConfig(kName, c.depth_tolerance_m > 0.0 && std::isfinite(c.depth_tolerance_m), "depth_tolerance_m",
                c.depth_tolerance_m, "> 0");
  RequireConfig(kName, c.noise_gate_sigmas >= 0.0 && std::isfinite(c.noise_gate_sigmas), "noise_gate_sigmas",
                c.noise_gate_sigmas, ">= 0");
  RequireConfig(kName, c.ransac_iterations >= 1, "ransac_iterations", static_cast<double>(c.ransac_iterations),
                ">= 1");
  RequireConfig(kName, c.ransac_tolerance_m > 0.0 && std::isfinite(c.ransac_tolerance_m), "ransac_tolerance_m",
                c.ransac_tolerance_m, "> 0");
  RequireConfig(kName, c.refit_rounds >= 1, "refit_rounds", static_cast<double>(c.refit_rounds), ">= 1");
  RequireConfig(kName, c.min_inliers >= 3, "min_inliers", static_cast<double>(c.min_inliers), ">= 3");
  RequireConfig(kName, c.min_eigen_gap >= 0.0 && std::isfinite(c.min_eigen_gap), "min_eigen_gap", c.min_eigen_gap,
                ">= 0");
  if (c.refine_icp) Validate(c.icp);
}

FeatureResult AlignFeatures(const PointCloud& source, const PointCloud& target, const Pose3& initial,
                            const FeatureOdometryConfig& config) {
  Validate(config);
  FeatureResult r;
  r.T_target_source = initial;
  if (!HasAmplitudeImage(source) || !HasAmplitudeImage(target)) {
    r.status = FeatureStatus::kNotOrganized;
    r.reason = std::string(HasAmplitudeImage(source) ? "target" : "source") +
               " is not an organized range image (at least 8×8) with an amplitude per pixel";
    return r;
  }
  const detail::ImageMatches im = detail::MatchAmplitudeImages(source, target, config);
  r.source_keypoints = im.source_keypoints;
  r.target_keypoints = im.target_keypoints;
  r.matches = im.matches.size();
  const Matches3d m = Lift(im.matches, source, target, config);
  r.matches_3d = m.source.size();
  if (m.source.size() < config.min_inliers) {
    r.status = FeatureStatus::kTooFewFeatures;
    r.reason = std::to_string(r.matches_3d) + " matches with valid 3D points (" + std::to_string(r.source_keypoints) +
               " and " + std::to_string(r.target_keypoints) + " keypoints, " + std::to_string(r.matches) +
               " ratio-test matches); need " + std::to_string(config.min_inliers);
    return r;
  }
  std::mt19937_64 rng(config.seed);
  Fit fit;
  if (config.model == RansacModel::kTranslation) {
    const Consensus c = RansacTranslation(m, initial, config, rng);
    r.ransac_inliers = c.inliers.size();
    fit = Refit(c, m, config);
    r.model = RansacModel::kTranslation;
  }
  if (config.model == RansacModel::kRigid ||
      config.try_rigid) {
    const Consensus c = RansacRigid(m, config, rng);
    Fit rigid = Refit(c, m, config);
    if (!fit.valid || (rigid.valid && Better(rigid.consensus, fit.consensus))) {
      fit = std::move(rigid);
      r.ransac_inliers = c.inliers.size();
      r.model = RansacModel::kRigid;
    }
  }
  r.inliers = fit.consensus.inliers.size();
  if (!fit.valid || r.inliers < config.min_inliers) {
    r.status = FeatureStatus::kTooFewInliers;
    r.reason = std::to_string(r.inliers) + " of " + std::to_string(r.matches_3d) + " matches agree within " +
               std::to_string(config.ransac_tolerance_m) + " m (or their noise gate); need " + std::to_string(config.min_inliers);
    return r;
  }
  r.T_target_source = fit.consensus.T;
  if (fit.eigen_gap < config.min_eigen_gap) {
    r.status = FeatureStatus::kDegenerate;
    r.reason = "the " + std::to_string(r.inliers) + " inliers leave the rotation free (Horn eigen gap " +
               std::to_string(fit.eigen_gap) + ")";
    return r;
  }
  r.covariance = FitCovariance(r.T_target_source, m, fit.consensus.inliers, r.rmse_m);
  r.status = FeatureStatus::kConverged;
  r.converged = true;
  if (config.refine_icp) {
    r.icp = AlignIcp(source, target, r.T_target_source, config.icp);
    if (r.icp.converged) {
      r.T_target_source = r.icp.T_target_source;
      r.refined = true;
    } else {
      r.reason = "ICP refinement " + ToString(r.icp.status) + " (" + r.icp.reason + "); the feature pose is kept";
    }
  }
  return r;
}

PoseWithCovariance Compose(const PoseWithCovariance& T_w_a, const PoseWithCovariance& T_a_b) {
  const Eigen::Matrix3d R = T_w_a.pose.rotation.toRotationMatrix();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = R;
  Ad.topRightCorner<3, 3>() = Skew(T_w_a.pose.translation) * R;
  Ad.bottomRightCorner<3, 3>() = R;
  PoseWithCovariance out;
  out.pose = T_w_a.pose * T_a_b.pose;
  out.covariance = T_w_a.covariance + Ad * T_a_b.covariance * Ad.transpose();
  return out;
}

}  // namespace facet::registration
