#include "refine_energy.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace facet::semantic::detail {

EnergyModel::EnergyModel(const std::vector<ModelPlane>& planes, const std::vector<PlaneConstraint>& constraints,
                         double constraint_weight, std::size_t wildcard_id) {
  std::vector<std::size_t> variable_of(planes.size(), planes.size());
  double total_points = 0.0;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    if (planes[i].label == wildcard_id) continue;
    variable_of[i] = index_.size();
    index_.push_back(i);
    const Eigen::Vector3d n = planes[i].plane.normal;
    const Eigen::Vector3d any = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = n.cross(any).normalized();
    n0_.push_back(n);
    u0_.push_back(u);
    v0_.push_back(n.cross(u));
    scatter_.push_back(planes[i].scatter);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(planes[i].scatter);
    Eigen::Matrix3d root;
    for (int m = 0; m < 3; ++m)
      root.row(m) = std::sqrt(std::max(0.0, eig.eigenvalues()(m))) * eig.eigenvectors().col(m).transpose();
    sqrt_scatter_.push_back(root);
    count_.push_back(static_cast<double>(planes[i].points));
    sqrt_count_.push_back(std::sqrt(static_cast<double>(planes[i].points)));
    total_points += static_cast<double>(planes[i].points);
  }
  weight_ = constraint_weight * total_points;
  for (const PlaneConstraint& c : constraints)
    if (variable_of[c.i] < planes.size() && variable_of[c.j] < planes.size())
      terms_.push_back({variable_of[c.i], variable_of[c.j], c.kind});
}

Eigen::Vector3d EnergyModel::Normal(std::size_t k, double a, double b) const {
  return std::cos(b) * (std::cos(a) * n0_[k] + std::sin(a) * u0_[k]) + std::sin(b) * v0_[k];
}
Eigen::Vector3d EnergyModel::NormalDAlpha(std::size_t k, double a, double b) const {
  return std::cos(b) * (-std::sin(a) * n0_[k] + std::cos(a) * u0_[k]);
}
Eigen::Vector3d EnergyModel::NormalDBeta(std::size_t k, double a, double b) const {
  return -std::sin(b) * (std::cos(a) * n0_[k] + std::sin(a) * u0_[k]) + std::cos(b) * v0_[k];
}

double EnergyModel::PointTerm(const double* x) const {
  double e = 0.0;
  for (std::size_t k = 0; k < index_.size(); ++k) {
    const Eigen::Vector3d n = Normal(k, x[3 * k], x[3 * k + 1]);
    e += n.dot(scatter_[k] * n) + count_[k] * x[3 * k + 2] * x[3 * k + 2];
  }
  return e;
}

double EnergyModel::Energy(const double* x) const {
  double e = PointTerm(x);
  for (const Term& t : terms_) {
    const Eigen::Vector3d na = Normal(t.a, x[3 * t.a], x[3 * t.a + 1]);
    const Eigen::Vector3d nb = Normal(t.b, x[3 * t.b], x[3 * t.b + 1]);
    const double c2 = t.kind == Relation::kParallel ? na.cross(nb).squaredNorm() : std::pow(na.dot(nb), 2);
    e += weight_ * c2;
  }
  return e;
}

std::vector<ModelPlane> EnergyModel::Apply(const std::vector<ModelPlane>& planes, const double* x) const {
  std::vector<ModelPlane> out = planes;
  for (std::size_t k = 0; k < index_.size(); ++k) {
    ModelPlane& p = out[index_[k]];
    const Eigen::Vector3d n = Normal(k, x[3 * k], x[3 * k + 1]).normalized();
    p.plane.normal = n;
    p.plane.d = x[3 * k + 2] - n.dot(p.centroid);
  }
  return out;
}

}  // namespace facet::semantic::detail
