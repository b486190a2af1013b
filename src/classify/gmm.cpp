#include "facet/classify/gmm.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace facet::classify {

double GaussianMixture::LogLikelihood(const Eigen::Vector3d& f) const {
  double best = -std::numeric_limits<double>::infinity();
  std::vector<double> terms(weights.size());
  for (std::size_t j = 0; j < weights.size(); ++j) {
    const Eigen::LLT<Eigen::Matrix3d> llt(covariances[j]);
    const Eigen::Vector3d z = llt.matrixL().solve(f - means[j]);
    const Eigen::Vector3d diag = llt.matrixL().toDenseMatrix().diagonal();
    const double log_det = 2.0 * diag.array().log().sum();
    terms[j] =
        std::log(weights[j]) - 0.5 * (z.squaredNorm() + log_det + 3.0 * std::log(2.0 * std::numbers::pi));
    best = std::max(best, terms[j]);
  }
  if (!std::isfinite(best)) return best;
  double sum = 0.0;
  for (double t : terms) sum += std::exp(t - best);
  return best + std::log(sum);
}

void GaussianMixture::Check() const {
  if (weights.empty()) throw std::invalid_argument("mixture has no component");
  if (means.size() != weights.size() || covariances.size() != weights.size())
    throw std::invalid_argument("mixture sizes disagree");
  for (std::size_t j = 0; j < weights.size(); ++j) {
    if (!(weights[j] > 0 && weights[j] <= 1))
      throw std::invalid_argument("component " + std::to_string(j) + ": weight " +
                                  std::to_string(weights[j]) + " not in (0, 1]");
    if (!means[j].allFinite())
      throw std::invalid_argument("component " + std::to_string(j) + ": mean not finite");
    const Eigen::Matrix3d& c = covariances[j];
    if (!c.allFinite() || (c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * c.cwiseAbs().maxCoeff() ||
        Eigen::LLT<Eigen::Matrix3d>(c).info() != Eigen::Success)
      throw std::invalid_argument("component " + std::to_string(j) +
                                  ": covariance not symmetric positive definite");
  }
}

void Validate(const EmConfig& c) {
  auto fail = [](const char* field, double v, const char* rule) {
    throw std::invalid_argument(std::string("EmConfig.") + field + " = " + std::to_string(v) + ": must be " +
                                rule);
  };
  if (c.components < 1 || c.components > 32) fail("components", c.components, "in 1..32");
  if (c.max_iterations < 1) fail("max_iterations", c.max_iterations, ">= 1");
  if (!(c.tolerance > 0)) fail("tolerance", c.tolerance, "> 0");
  if (c.min_samples_per_component < 1) fail("min_samples_per_component", c.min_samples_per_component, ">= 1");
}

}  // namespace facet::classify
