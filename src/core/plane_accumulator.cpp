#include "facet/core/plane_accumulator.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace facet {

PlaneAccumulator& PlaneAccumulator::operator+=(const PlaneAccumulator& o) {
  // Re-express o's sums about this origin: q' = q − δ with δ = origin_ − o.origin_.
  const Eigen::Vector3d delta = origin_ - o.origin_;
  const double n = static_cast<double>(o.count_);
  const Eigen::Vector3d s = o.sum_ - n * delta;
  sum_sq_ += o.sum_sq_ - o.sum_ * delta.transpose() - delta * o.sum_.transpose() + n * delta * delta.transpose();
  sum_ += s;
  count_ += o.count_;
  return *this;
}

void PlaneAccumulator::Clear() {
  count_ = 0;
  sum_.setZero();
  sum_sq_.setZero();
}

Eigen::Vector3d PlaneAccumulator::Centroid() const {
  if (count_ == 0) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return origin_ + sum_ / static_cast<double>(count_);
}

Eigen::Matrix3d PlaneAccumulator::Covariance() const {
  if (count_ == 0) return Eigen::Matrix3d::Zero();
  const double n = static_cast<double>(count_);
  const Eigen::Vector3d mean = sum_ / n;
  return sum_sq_ / n - mean * mean.transpose();
}

double PlaneAccumulator::MseWith(const Eigen::Vector3d& p) const {
  PlaneAccumulator tmp = *this;
  tmp.Add(p);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(tmp.Covariance(), Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(0));
}

PlaneFit PlaneAccumulator::Fit() const {
  PlaneFit fit;
  if (count_ < 3) return fit;
  fit.centroid = Centroid();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(Covariance());
  fit.eigenvalues = es.eigenvalues().cwiseMax(0.0);
  fit.eigenvectors = es.eigenvectors();
  if (!SpansAPlane(fit.eigenvalues)) return fit;  // collinear or coincident
  const double total = fit.eigenvalues.sum();
  fit.plane = Plane::FromPointNormal(fit.centroid, fit.eigenvectors.col(0));
  fit.mse = fit.eigenvalues(0);
  fit.curvature = total > 0 ? fit.eigenvalues(0) / total : 0.0;
  fit.valid = true;
  return fit;
}

}  // namespace facet
