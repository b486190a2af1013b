#include "facet/scanmatch/loop_consistency.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace facet::scanmatch {

UncertainPose2 Compose(const UncertainPose2& a, const UncertainPose2& b) {
  const double c = std::cos(a.T.theta), s = std::sin(a.T.theta);
  Eigen::Matrix3d Ja = Eigen::Matrix3d::Identity();  // ∂(a ∘ b)/∂a
  Ja(0, 2) = -s * b.T.x - c * b.T.y;
  Ja(1, 2) = c * b.T.x - s * b.T.y;
  Eigen::Matrix3d Jb = Eigen::Matrix3d::Identity();  // ∂(a ∘ b)/∂b
  Jb.topLeftCorner<2, 2>() << c, -s, s, c;
  return {a.T * b.T, Ja * a.covariance * Ja.transpose() + Jb * b.covariance * Jb.transpose()};
}

UncertainPose2 Invert(const UncertainPose2& a) {
  const double c = std::cos(a.T.theta), s = std::sin(a.T.theta);
  Eigen::Matrix3d J;  // ∂(a⁻¹)/∂a, a⁻¹ = (−Rᵀt, −θ)
  J << -c, -s, s * a.T.x - c * a.T.y,  //
      s, -c, c * a.T.x + s * a.T.y,    //
      0, 0, -1;
  return {a.T.Inverse(), J * a.covariance * J.transpose()};
}

UncertainPose2 ChainBetween(const std::vector<Pose2>& poses, const std::vector<double>& travel, std::size_t a,
                            std::size_t b, const EdgeNoise& noise) {
  const std::size_t lo = std::min(a, b), hi = std::max(a, b);
  UncertainPose2 chain;  // T_lo_k
  for (std::size_t k = lo; k < hi; ++k) {
    const double d = std::max(travel[k + 1] - travel[k], noise.min_step_m);
    UncertainPose2 step{poses[k].Inverse() * poses[k + 1], Eigen::Matrix3d::Zero()};
    step.covariance.diagonal() << noise.sigma_m * noise.sigma_m * d, noise.sigma_m * noise.sigma_m * d,
        noise.sigma_rad * noise.sigma_rad * d;
    chain = Compose(chain, step);
  }
  return a <= b ? chain : Invert(chain);
}

double PairDisagreementChi2(const ClosureMeasurement& c1, const ClosureMeasurement& c2,
                            const std::vector<Pose2>& poses, const std::vector<double>& travel,
                            const EdgeNoise& noise) {
  Eigen::Matrix3d loop = Eigen::Matrix3d::Zero();
  loop.diagonal() << noise.loop_sigma_m * noise.loop_sigma_m, noise.loop_sigma_m * noise.loop_sigma_m,
      noise.loop_sigma_rad * noise.loop_sigma_rad;
  const UncertainPose2 m1{c1.T_from_to, loop * (c1.sigma_scale * c1.sigma_scale)},
      m2{c2.T_from_to, loop * (c2.sigma_scale * c2.sigma_scale)};
  const UncertainPose2 via1 = Compose(m1, ChainBetween(poses, travel, c1.to, c2.to, noise));
  const UncertainPose2 via2 = Compose(ChainBetween(poses, travel, c1.from, c2.from, noise), m2);
  const Eigen::Vector3d e(via1.T.x - via2.T.x, via1.T.y - via2.T.y, WrapAngle(via1.T.theta - via2.T.theta));
  const Eigen::Matrix3d S = via1.covariance + via2.covariance;
  return e.dot(S.ldlt().solve(e));
}

}  // namespace facet::scanmatch
