#pragma once
/// \file A Gaussian mixture over 3-D feature vectors (seed 002 eq. 22), trained by EM.
///
/// Training uses OpenCV's cv::ml::EM (full covariances, k-means initialisation); the mixture is
/// copied out into this plain value type, so evaluating, saving and loading need no OpenCV and
/// no OpenCV type appears in this header.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace facet::classify {

struct GaussianMixture {
  std::vector<double> weights;               ///< w_j, sum 1
  std::vector<Eigen::Vector3d> means;        ///< μ_j
  std::vector<Eigen::Matrix3d> covariances;  ///< Σ_j, symmetric positive definite

  std::size_t components() const { return weights.size(); }
  /// log p(f) = log Σ_j w_j N(f; μ_j, Σ_j), evaluated stably (log-sum-exp).
  double LogLikelihood(const Eigen::Vector3d& f) const;
  /// Throws std::invalid_argument when sizes disagree, a weight is not in (0, 1], or a
  /// covariance is not symmetric positive definite.
  void Check() const;
};

struct EmConfig {
  std::uint32_t components = 4;        ///< [-], in 1..32: Gaussians per class (fewer when samples are few)
  std::uint32_t max_iterations = 100;  ///< [-], >= 1
  double tolerance = 1e-4;             ///< [-], > 0: relative change of the log-likelihood that stops EM
  std::uint32_t min_samples_per_component = 10;  ///< [-], >= 1: caps components at samples / this
  std::uint64_t seed = 1;  ///< k-means initialisation seed (results are deterministic for a seed)
};
/// Throws std::invalid_argument naming the field.
void Validate(const EmConfig& config);

enum class EmStatus : std::uint8_t { kOk = 0, kTooFewSamples = 1, kFailed = 2 };

struct EmResult {
  EmStatus status = EmStatus::kFailed;
  GaussianMixture mixture;      ///< empty unless kOk
  double log_likelihood = 0.0;  ///< mean per sample at the end
};

/// Fits a mixture to `samples`. Fewer than min_samples_per_component samples: kTooFewSamples.
/// `min_variance` is added to the diagonal of every covariance (features are expected to be
/// standardised first).
EmResult TrainMixture(const std::vector<Eigen::Vector3d>& samples, const EmConfig& config,
                      double min_variance = 1e-6);

}  // namespace facet::classify
