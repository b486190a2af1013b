#include "facet/classify/gmm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace facet::classify {
namespace {

std::vector<Eigen::Vector3d> TwoBlobs(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> s;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d centre = i % 4 == 0 ? Eigen::Vector3d(5, 0, 0) : Eigen::Vector3d(-2, 1, 0);
    s.push_back(centre + Eigen::Vector3d(g(rng), 0.5 * g(rng), 0.2 * g(rng)));
  }
  return s;
}

TEST(GaussianMixture, OneComponentMatchesTheNormalDensity) {
  GaussianMixture m;
  m.weights = {1.0};
  m.means = {Eigen::Vector3d(1, 2, 3)};
  m.covariances = {Eigen::Vector3d(4, 1, 0.25).asDiagonal()};
  const Eigen::Vector3d f(2, 2, 3.5);
  const double expected = -0.5 * (0.25 + 0.0 + 1.0) - 0.5 * std::log(std::pow(2 * std::numbers::pi, 3) * 1.0);
  EXPECT_NEAR(m.LogLikelihood(f), expected, 1e-12);
}

TEST(TrainMixture, RecoversTwoSeparatedBlobsAndIsDeterministic) {
  EmConfig config;
  config.components = 2;
  const auto samples = TwoBlobs(4000, 3);
  const EmResult a = TrainMixture(samples, config);
  ASSERT_EQ(a.status, EmStatus::kOk);
  ASSERT_EQ(a.mixture.components(), 2u);
  const std::size_t big = a.mixture.weights[0] > a.mixture.weights[1] ? 0 : 1;
  EXPECT_NEAR(a.mixture.weights[big], 0.75, 0.03);
  EXPECT_LT((a.mixture.means[big] - Eigen::Vector3d(-2, 1, 0)).norm(), 0.1);
  EXPECT_LT((a.mixture.means[1 - big] - Eigen::Vector3d(5, 0, 0)).norm(), 0.1);
  EXPECT_NEAR(a.mixture.covariances[big](1, 1), 0.25, 0.03);
  const EmResult b = TrainMixture(samples, config);
  EXPECT_EQ(a.mixture.means[0], b.mixture.means[0]);
  EXPECT_GT(a.mixture.LogLikelihood(Eigen::Vector3d(5, 0, 0)),
            a.mixture.LogLikelihood(Eigen::Vector3d(1.5, 0, 0)));
}

TEST(TrainMixture, TooFewSamplesIsAStatusAndIdenticalSamplesDoNotBreakIt) {
  EmConfig config;
  EXPECT_EQ(TrainMixture(std::vector<Eigen::Vector3d>(5, Eigen::Vector3d::Ones()), config).status,
            EmStatus::kTooFewSamples);
  const EmResult same = TrainMixture(std::vector<Eigen::Vector3d>(200, Eigen::Vector3d::Ones()), config);
  if (same.status == EmStatus::kOk) {
    EXPECT_NO_THROW(same.mixture.Check());
    EXPECT_TRUE(std::isfinite(same.mixture.LogLikelihood(Eigen::Vector3d::Ones())));
  }
  config.components = 0;
  EXPECT_THROW(TrainMixture(TwoBlobs(100, 1), config), std::invalid_argument);
}

TEST(GaussianMixture, CheckRejectsBrokenMixtures) {
  GaussianMixture m;
  EXPECT_THROW(m.Check(), std::invalid_argument);
  m.weights = {1.0};
  m.means = {Eigen::Vector3d::Zero()};
  m.covariances = {Eigen::Matrix3d::Zero()};
  EXPECT_THROW(m.Check(), std::invalid_argument);
  m.covariances = {Eigen::Matrix3d::Identity()};
  EXPECT_NO_THROW(m.Check());
  m.weights = {1.5};
  EXPECT_THROW(m.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace facet::classify
