#include "facet/registration/horn.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace facet::registration {

HornResult HornAlign(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                     const std::vector<double>& weights) {
  if (source.size() != target.size() || (!weights.empty() && weights.size() != source.size()))
    throw std::invalid_argument("HornAlign: " + std::to_string(source.size()) + " source points, " +
                                std::to_string(target.size()) + " target points, " +
                                std::to_string(weights.size()) + " weights");
  HornResult r;
  double w_sum = 0.0;
  std::size_t used = 0;
  Eigen::Vector3d p_mean = Eigen::Vector3d::Zero(), q_mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < source.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (!(w > 0.0)) continue;
    if (!source[i].allFinite() || !target[i].allFinite() || !std::isfinite(w)) return r;
    w_sum += w;
    p_mean += w * source[i];
    q_mean += w * target[i];
    ++used;
  }
  if (used < 3) return r;
  p_mean /= w_sum;
  q_mean /= w_sum;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  // S(a, b) = Σ w p'_a q'_b
  for (std::size_t i = 0; i < source.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (!(w > 0.0)) continue;
    S.noalias() += w * (source[i] - p_mean) * (target[i] - q_mean).transpose();
  }
  const double sxx = S(0, 0), sxy = S(0, 1), sxz = S(0, 2), syx = S(1, 0), syy = S(1, 1), syz = S(1, 2),
               szx = S(2, 0), szy = S(2, 1), szz = S(2, 2);
  Eigen::Matrix4d N;
  N << sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,  //
      syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,   //
      szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,  //
      sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N);
  const Eigen::Vector4d q = es.eigenvectors().col(3);  // largest eigenvalue: (w, x, y, z)
  const double top = es.eigenvalues()(3), second = es.eigenvalues()(2);
  r.eigen_gap = std::abs(top) > 0.0 ? (top - second) / std::abs(top) : 0.0;
  const Eigen::Quaterniond rotation = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized();
  r.T_target_source = Pose3(rotation, q_mean - rotation * p_mean);
  double sq = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (w > 0.0) sq += w * (r.T_target_source * source[i] - target[i]).squaredNorm();
  }
  r.rmse_m = std::sqrt(sq / w_sum);
  r.valid = true;
  return r;
}

}  // namespace facet::registration
