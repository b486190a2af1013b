// The three minimisers of the refinement energy: NLopt's PRAXIS (Powell) and Nelder–Mead, and
// Ceres' Levenberg–Marquardt with analytic Jacobians.
#include <ceres/ceres.h>

#include <nlopt.hpp>

#include "refine_energy.hpp"

namespace facet::semantic::detail {

namespace {

struct NloptData {
  const EnergyModel* model = nullptr;
  std::size_t evaluations = 0;
};

double NloptObjective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  auto* d = static_cast<NloptData*>(data);
  ++d->evaluations;
  return d->model->Energy(x.data());
}

// r = (√λ_m e_m · n, m = 0..2; √N d): Σ r² = nᵀ S n + N d².
class PointCost final : public ceres::SizedCostFunction<4, 3> {
 public:
  PointCost(const EnergyModel& m, std::size_t k) : m_(m), k_(k) {}
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    const double a = p[0][0], b = p[0][1], d = p[0][2];
    const Eigen::Matrix3d& root = m_.SqrtScatter(k_);
    const Eigen::Vector3d rn = root * m_.Normal(k_, a, b);
    r[0] = rn(0);
    r[1] = rn(1);
    r[2] = rn(2);
    r[3] = m_.SqrtCount(k_) * d;
    if (jac && jac[0]) {
      const Eigen::Vector3d ra = root * m_.NormalDAlpha(k_, a, b), rb = root * m_.NormalDBeta(k_, a, b);
      double* J = jac[0];  // row-major 4 × 3
      for (int row = 0; row < 3; ++row) {
        J[3 * row] = ra(row);
        J[3 * row + 1] = rb(row);
        J[3 * row + 2] = 0.0;
      }
      J[9] = 0.0;
      J[10] = 0.0;
      J[11] = m_.SqrtCount(k_);
    }
    return true;
  }

 private:
  const EnergyModel& m_;
  std::size_t k_;
};

// Parallel: r = √w (n_a × n_b), Σ r² = w sin²θ.
class ParallelCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  ParallelCost(const EnergyModel& m, std::size_t a, std::size_t b) : m_(m), a_(a), b_(b) {}
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    const double s = std::sqrt(m_.Weight());
    const Eigen::Vector3d na = m_.Normal(a_, p[0][0], p[0][1]), nb = m_.Normal(b_, p[1][0], p[1][1]);
    const Eigen::Vector3d c = s * na.cross(nb);
    for (int i = 0; i < 3; ++i) r[i] = c(i);
    if (!jac) return true;
    const Eigen::Vector3d cols[2][2] = {
        {s * m_.NormalDAlpha(a_, p[0][0], p[0][1]).cross(nb), s * m_.NormalDBeta(a_, p[0][0], p[0][1]).cross(nb)},
        {s * na.cross(m_.NormalDAlpha(b_, p[1][0], p[1][1])), s * na.cross(m_.NormalDBeta(b_, p[1][0], p[1][1]))}};
    for (int block = 0; block < 2; ++block) {
      if (!jac[block]) continue;
      for (int row = 0; row < 3; ++row) {
        jac[block][3 * row] = cols[block][0](row);
        jac[block][3 * row + 1] = cols[block][1](row);
        jac[block][3 * row + 2] = 0.0;
      }
    }
    return true;
  }

 private:
  const EnergyModel& m_;
  std::size_t a_, b_;
};

// Orthogonal: r = √w (n_a · n_b), r² = w cos²θ.
class OrthogonalCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  OrthogonalCost(const EnergyModel& m, std::size_t a, std::size_t b) : m_(m), a_(a), b_(b) {}
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    const double s = std::sqrt(m_.Weight());
    const Eigen::Vector3d na = m_.Normal(a_, p[0][0], p[0][1]), nb = m_.Normal(b_, p[1][0], p[1][1]);
    r[0] = s * na.dot(nb);
    if (!jac) return true;
    if (jac[0]) {
      jac[0][0] = s * m_.NormalDAlpha(a_, p[0][0], p[0][1]).dot(nb);
      jac[0][1] = s * m_.NormalDBeta(a_, p[0][0], p[0][1]).dot(nb);
      jac[0][2] = 0.0;
    }
    if (jac[1]) {
      jac[1][0] = s * na.dot(m_.NormalDAlpha(b_, p[1][0], p[1][1]));
      jac[1][1] = s * na.dot(m_.NormalDBeta(b_, p[1][0], p[1][1]));
      jac[1][2] = 0.0;
    }
    return true;
  }

 private:
  const EnergyModel& m_;
  std::size_t a_, b_;
};

// One residual block per labelled plane and one per constraint, on the parameters in x.
void AddBlocks(ceres::Problem& problem, const EnergyModel& model, std::vector<double>& x) {
  for (std::size_t k = 0; k < model.VariablePlanes(); ++k)
    problem.AddResidualBlock(new PointCost(model, k), nullptr, x.data() + 3 * k);
  for (const EnergyModel::Term& t : model.Terms()) {
    double* pa = x.data() + 3 * t.a;
    double* pb = x.data() + 3 * t.b;
    if (t.kind == Relation::kParallel)
      problem.AddResidualBlock(new ParallelCost(model, t.a, t.b), nullptr, pa, pb);
    else
      problem.AddResidualBlock(new OrthogonalCost(model, t.a, t.b), nullptr, pa, pb);
  }
}

}  // namespace

LeastSquares EvaluateLeastSquares(const EnergyModel& model, std::vector<double> x) {
  ceres::Problem problem;
  AddBlocks(problem, model, x);
  ceres::Problem::EvaluateOptions options;
  for (std::size_t k = 0; k < model.VariablePlanes(); ++k) options.parameter_blocks.push_back(x.data() + 3 * k);
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  problem.Evaluate(options, nullptr, &residuals, nullptr, &crs);
  LeastSquares out;
  out.residuals = Eigen::Map<const Eigen::VectorXd>(residuals.data(), static_cast<Eigen::Index>(residuals.size()));
  out.jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int i = crs.rows[static_cast<std::size_t>(r)]; i < crs.rows[static_cast<std::size_t>(r) + 1]; ++i)
      out.jacobian(r, crs.cols[static_cast<std::size_t>(i)]) = crs.values[static_cast<std::size_t>(i)];
  return out;
}

std::size_t MinimiseNlopt(const EnergyModel& model, Optimizer optimizer, const RefineConfig& config,
                          std::vector<double>& x, bool& failed) {
  failed = false;
  const auto n = static_cast<unsigned>(x.size());
  nlopt::opt opt(optimizer == Optimizer::kPowell ? nlopt::LN_PRAXIS : nlopt::LN_NELDERMEAD, n);
  NloptData data{&model, 0};
  opt.set_min_objective(NloptObjective, &data);
  opt.set_ftol_rel(config.relative_tolerance);
  opt.set_maxeval(static_cast<int>(config.max_evaluations));
  std::vector<double> step(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) step[k] = k % 3 == 2 ? 0.01 : 0.01;  // [rad], [m]
  opt.set_initial_step(step);
  double value = 0.0;
  const std::vector<double> start = x;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // x holds the best point found: a normal end for a derivative-free method.
  } catch (const std::exception&) {
    x = start;
    failed = true;
  }
  return data.evaluations;
}

std::size_t MinimiseCeres(const EnergyModel& model, const RefineConfig& config, std::vector<double>& x,
                          bool& failed) {
  ceres::Problem problem;
  AddBlocks(problem, model, x);
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = static_cast<int>(std::min<std::size_t>(config.max_evaluations, 100000));
  options.function_tolerance = config.relative_tolerance;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  const std::vector<double> start = x;
  ceres::Solve(options, &problem, &summary);
  failed = summary.termination_type == ceres::FAILURE;
  if (failed) x = start;
  return static_cast<std::size_t>(summary.num_residual_evaluations + summary.num_jacobian_evaluations);
}

}  // namespace facet::semantic::detail
