// EM for one Gaussian mixture through OpenCV's cv::ml::EM (the only file that sees OpenCV).
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "facet/classify/gmm.hpp"

namespace facet::classify {

EmResult TrainMixture(const std::vector<Eigen::Vector3d>& samples, const EmConfig& config,
                      double min_variance) {
  Validate(config);
  EmResult result;
  const std::size_t usable = samples.size() / config.min_samples_per_component;
  if (usable < 1) {
    result.status = EmStatus::kTooFewSamples;
    return result;
  }
  const int clusters = static_cast<int>(std::min<std::size_t>(config.components, usable));
  cv::Mat data(static_cast<int>(samples.size()), 3, CV_64F);
  for (int i = 0; i < data.rows; ++i)
    for (int d = 0; d < 3; ++d) data.at<double>(i, d) = samples[static_cast<std::size_t>(i)](d);
  cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
  em->setClustersNumber(clusters);
  em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                       static_cast<int>(config.max_iterations), config.tolerance));
  // k-means initialisation draws from OpenCV's thread-local generator: seed it for repeatability.
  cv::theRNG() = cv::RNG(config.seed);
  cv::Mat log_likelihoods;
  bool ok = false;
  try {
    ok = em->trainEM(data, log_likelihoods, cv::noArray(), cv::noArray());
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) return result;
  const cv::Mat weights = em->getWeights();
  const cv::Mat means = em->getMeans();
  std::vector<cv::Mat> covs;
  em->getCovs(covs);
  GaussianMixture& m = result.mixture;
  double total = 0.0;
  for (int j = 0; j < clusters; ++j) {
    const double w = weights.at<double>(0, j);
    if (!(w > 0) || !std::isfinite(w)) continue;  // an emptied component
    Eigen::Vector3d mu;
    Eigen::Matrix3d cov;
    for (int a = 0; a < 3; ++a) {
      mu(a) = means.at<double>(j, a);
      for (int b = 0; b < 3; ++b) cov(a, b) = covs[static_cast<std::size_t>(j)].at<double>(a, b);
    }
    cov = 0.5 * (cov + cov.transpose()).eval();
    cov.diagonal().array() += min_variance;  // ridge: keeps Σ positive definite
    m.weights.push_back(w);
    m.means.push_back(mu);
    m.covariances.push_back(cov);
    total += w;
  }
  if (m.weights.empty()) return result;
  for (double& w : m.weights) w /= total;
  try {
    m.Check();
  } catch (const std::invalid_argument&) {
    result.mixture = {};
    return result;
  }
  result.log_likelihood = cv::mean(log_likelihoods)[0];
  result.status = EmStatus::kOk;
  return result;
}

}  // namespace facet::classify
