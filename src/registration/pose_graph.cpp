#include "facet/registration/pose_graph.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <stdexcept>

namespace facet::registration {

std::string ToString(PoseGraphStatus status) {
  switch (status) {
    case PoseGraphStatus::kConverged: return "converged";
    case PoseGraphStatus::kNotConverged: return "not_converged";
    case PoseGraphStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

void Validate(const PoseGraphConfig& c) {
  auto fail = [](const char* field, const std::string& want, double got) {
    throw std::invalid_argument(std::string("PoseGraphConfig.") + field + " must be " + want + ", got " +
                                std::to_string(got));
  };
  if (!(c.translation_sigma_m > 0.0) || !std::isfinite(c.translation_sigma_m))
    fail("translation_sigma_m", "finite and > 0", c.translation_sigma_m);
  if (!(c.rotation_sigma_rad > 0.0) || !std::isfinite(c.rotation_sigma_rad))
    fail("rotation_sigma_rad", "finite and > 0", c.rotation_sigma_rad);
  if (!(c.huber_scale >= 0.0) || !std::isfinite(c.huber_scale)) fail("huber_scale", "finite and >= 0", c.huber_scale);
  if (c.max_iterations < 1 || c.max_iterations > 10000)
    fail("max_iterations", "in 1..10000", static_cast<double>(c.max_iterations));
}

namespace {

// Residual of one edge: the error pose E = T_ij⁻¹ · T_i⁻¹ · T_j as (2·vec(q_E) / σ_r, t_E / σ_t).
struct EdgeResidual {
  Eigen::Quaterniond q_ij;
  Eigen::Vector3d t_ij;
  double inv_sigma_t, inv_sigma_r;

  template <typename T>
  bool operator()(const T* ti, const T* qi, const T* tj, const T* qj, T* out) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> Ti(ti), Tj(tj);
    const Eigen::Map<const Eigen::Quaternion<T>> Qi(qi), Qj(qj);
    const Eigen::Quaternion<T> Qi_inv = Qi.conjugate();
    const Eigen::Quaternion<T> q_rel = Qi_inv * Qj;              // rotation of T_i⁻¹·T_j
    const Eigen::Matrix<T, 3, 1> t_rel = Qi_inv * (Tj - Ti);     // translation of T_i⁻¹·T_j
    const Eigen::Quaternion<T> q_meas_inv = q_ij.conjugate().cast<T>();
    const Eigen::Quaternion<T> q_err = q_meas_inv * q_rel;
    const Eigen::Matrix<T, 3, 1> t_err = q_meas_inv * (t_rel - t_ij.cast<T>());
    const T sign = q_err.w() < T(0) ? T(-1) : T(1);  // the shorter way round
    for (int k = 0; k < 3; ++k) {
      out[k] = T(2.0 * inv_sigma_r) * sign * q_err.vec()(k);
      out[k + 3] = T(inv_sigma_t) * t_err(k);
    }
    return true;
  }
};

}  // namespace

PoseGraphResult OptimizePoseGraph(const std::vector<Pose3>& initial, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphConfig& config) {
  Validate(config);
  PoseGraphResult r;
  r.poses = initial;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const PoseGraphEdge& g = edges[e];
    const bool finite = g.T_from_to.translation.allFinite() && g.T_from_to.rotation.coeffs().allFinite() &&
                        std::isfinite(g.weight) && g.weight > 0.0;
    if (g.from >= initial.size() || g.to >= initial.size() || g.from == g.to || !finite) {
      r.reason = "edge " + std::to_string(e) + " (" + std::to_string(g.from) + " -> " + std::to_string(g.to) +
                 ") names a missing pose, joins a pose to itself, or is not finite (" +
                 std::to_string(initial.size()) + " poses)";
      return r;
    }
  }
  if (initial.size() < 2 || edges.empty()) {
    r.status = PoseGraphStatus::kConverged;  // nothing to move
    return r;
  }
  std::vector<Eigen::Vector3d> t(initial.size());
  std::vector<Eigen::Quaterniond> q(initial.size());
  for (std::size_t i = 0; i < initial.size(); ++i) {
    t[i] = initial[i].translation;
    q[i] = initial[i].rotation.normalized();
  }
  ceres::Problem problem;
  for (const PoseGraphEdge& g : edges) {
    const double s = 1.0 / std::sqrt(g.weight);
    auto* cost = new ceres::AutoDiffCostFunction<EdgeResidual, 6, 3, 4, 3, 4>(new EdgeResidual{
        g.T_from_to.rotation.normalized(), g.T_from_to.translation, 1.0 / (config.translation_sigma_m * s),
        1.0 / (config.rotation_sigma_rad * s)});
    ceres::LossFunction* loss = config.huber_scale > 0.0 ? new ceres::HuberLoss(config.huber_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, t[g.from].data(), q[g.from].coeffs().data(), t[g.to].data(),
                             q[g.to].coeffs().data());
  }
  for (std::size_t i = 0; i < initial.size(); ++i)
    if (problem.HasParameterBlock(q[i].coeffs().data()))
      problem.SetManifold(q[i].coeffs().data(), new ceres::EigenQuaternionManifold);
  if (problem.HasParameterBlock(t[0].data())) {
    problem.SetParameterBlockConstant(t[0].data());
    problem.SetParameterBlockConstant(q[0].coeffs().data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = static_cast<int>(config.max_iterations);
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  for (std::size_t i = 0; i < initial.size(); ++i) r.poses[i] = Pose3(q[i].normalized(), t[i]);
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.iterations = summary.iterations.size();
  r.status = summary.termination_type == ceres::CONVERGENCE ? PoseGraphStatus::kConverged : PoseGraphStatus::kNotConverged;
  if (r.status != PoseGraphStatus::kConverged) r.reason = summary.BriefReport();
  return r;
}

}  // namespace facet::registration
