#pragma once
// Internal: the refinement energy E over the parameters (α, β, d) of the labelled planes.
#include <Eigen/Core>
#include <vector>

#include "facet/semantic/refine.hpp"

namespace facet::semantic::detail {

class EnergyModel {
 public:
  /// Every plane whose label differs from `wildcard_id` gets 3 parameters, start 0.
  EnergyModel(const std::vector<ModelPlane>& planes, const std::vector<PlaneConstraint>& constraints,
              double constraint_weight, std::size_t wildcard_id);

  std::size_t ParameterCount() const { return 3 * index_.size(); }
  std::size_t VariablePlanes() const { return index_.size(); }
  double Weight() const { return weight_; }
  /// E at parameters x (ParameterCount() values).
  double Energy(const double* x) const;
  double PointTerm(const double* x) const;
  /// n(α, β) of variable plane k and its derivatives.
  Eigen::Vector3d Normal(std::size_t k, double alpha, double beta) const;
  Eigen::Vector3d NormalDAlpha(std::size_t k, double alpha, double beta) const;
  Eigen::Vector3d NormalDBeta(std::size_t k, double alpha, double beta) const;
  /// The planes with the parameters applied.
  std::vector<ModelPlane> Apply(const std::vector<ModelPlane>& planes, const double* x) const;

  struct Term {
    std::size_t a = 0, b = 0;  // variable plane indices
    Relation kind = Relation::kParallel;
  };
  const std::vector<Term>& Terms() const { return terms_; }
  /// S = Σ λ e eᵀ of variable plane k: √λ_m e_m as the rows of a 3×3 matrix; and √N.
  const Eigen::Matrix3d& SqrtScatter(std::size_t k) const { return sqrt_scatter_[k]; }
  double SqrtCount(std::size_t k) const { return sqrt_count_[k]; }

 private:
  std::vector<std::size_t> index_;  // variable plane k -> model plane index
  std::vector<Eigen::Vector3d> n0_, u0_, v0_;
  std::vector<Eigen::Matrix3d> scatter_, sqrt_scatter_;
  std::vector<double> count_, sqrt_count_;
  std::vector<Term> terms_;
  double weight_ = 0.0;
};

/// The least-squares form that Ceres minimises, Σ r² = model.Energy(x): residuals and their
/// analytic Jacobian (dense, rows = residuals, columns = parameters), for tests.
struct LeastSquares {
  Eigen::VectorXd residuals;
  Eigen::MatrixXd jacobian;
};
LeastSquares EvaluateLeastSquares(const EnergyModel& model, std::vector<double> x);

/// Minimises model.Energy from x (in place); returns energy evaluations.
std::size_t MinimiseNlopt(const EnergyModel& model, Optimizer optimizer, const RefineConfig& config,
                          std::vector<double>& x, bool& failed);
std::size_t MinimiseCeres(const EnergyModel& model, const RefineConfig& config, std::vector<double>& x,
                          bool& failed);

}  // namespace facet::semantic::detail
