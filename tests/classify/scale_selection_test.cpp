#include "facet/classify/scale_selection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

using testing::AddLine;
using testing::AddPlane;
using testing::AddSphere;
using testing::Finish;

ScaleSelectionResult SelectAt(const PointCloud& cloud, std::vector<std::size_t> queries,
                              const ScaleSelectionConfig& config = {},
                              std::vector<double>* history = nullptr) {
  return SelectScales(cloud, queries, config, history);
}

TEST(NoiseModel, SeedCalibrationAtItsEndsLinearBetweenClampedOutside) {
  const RangeNoiseConfig c;
  EXPECT_DOUBLE_EQ(NoiseSigma(c, 1.0), 0.0037);
  EXPECT_DOUBLE_EQ(NoiseSigma(c, 60.0), 0.0125);
  EXPECT_NEAR(NoiseSigma(c, 30.5), 0.5 * (0.0037 + 0.0125), 1e-12);
  EXPECT_DOUBLE_EQ(NoiseSigma(c, 0.2), 0.0037);
  EXPECT_DOUBLE_EQ(NoiseSigma(c, 500.0), 0.0125);
  EXPECT_DOUBLE_EQ(NoiseSigma(c, std::nan("")), 0.0125);
  RangeNoiseConfig bad;
  bad.range_far_m = 0.5;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

TEST(OptimalRadius, FollowsEquation18) {
  // r³ = (d1 σ / √(ε ρ) + d2 σ²) / κ
  const double r = OptimalRadius(1.0, 4.0, 0.1, 0.01, 1000.0, 2.0);
  EXPECT_NEAR(r * r * r, (0.01 / std::sqrt(100.0) + 4.0 * 1e-4) / 2.0, 1e-15);
  // More curvature, smaller support; more noise, larger support.
  EXPECT_LT(OptimalRadius(1, 4, 0.1, 0.01, 1000, 20), r);
  EXPECT_GT(OptimalRadius(1, 4, 0.1, 0.02, 1000, 2), r);
}

TEST(SelectScales, NoisyPlaneGivesTheTrueNormalAndMoreSensorNoiseALargerSupport) {
  PointCloud c;
  AddPlane(c, 60, 0.02, 0.002, 7);
  Finish(c);
  c.sensor_pose.translation = Eigen::Vector3d(0.6, 0.6, 5.0);
  ScaleSelectionConfig config;
  config.assumed_range_m = 5.0;
  std::vector<std::size_t> queries;
  for (int i = 10; i < 50; i += 4) queries.push_back(static_cast<std::size_t>(i * 60 + 30));
  const auto quiet = SelectAt(c, queries, config);
  config.noise.sigma_near_m *= 10;
  config.noise.sigma_far_m *= 10;
  const auto loud = SelectAt(c, queries, config);
  double k_quiet = 0, k_loud = 0, cos_sum = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    ASSERT_TRUE(HasEigenvalues(quiet.points[i].status)) << ToString(quiet.points[i].status);
    EXPECT_GE(quiet.points[i].k, config.k_min);
    k_quiet += quiet.points[i].k;
    k_loud += loud.points[i].k;
    cos_sum += quiet.points[i].normal.z();  // turned towards the sensor above
  }
  EXPECT_GT(k_loud, 2 * k_quiet);  // eq. 18: r grows with σn
  EXPECT_GT(cos_sum / static_cast<double>(queries.size()), std::cos(5.0 * std::numbers::pi / 180.0));
}

TEST(SelectScales, HighCurvatureGetsASmallerSupportThanAPlaneOfTheSameDensity) {
  PointCloud c;
  AddSphere(c, 4000, 0.15, Eigen::Vector3f(0, 0, 0));  // spacing ≈ 0.0084 m
  AddPlane(c, 80, 0.0084, 0.0005, 3, Eigen::Vector3f(2, 0, 0));
  Finish(c);
  ScaleSelectionConfig config;
  config.assumed_range_m = 2.0;
  const auto r = SelectAt(c, {100, 2000, 4000 + 40 * 80 + 40}, config);
  const PointScale& plane = r.points[2];
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(HasEigenvalues(r.points[i].status));
    EXPECT_LT(r.points[i].k, plane.k / 2) << "sphere point " << i;
  }
}

TEST(SelectScales, DampedIterationsStayInBoundsAndStopAtMaxCount) {
  PointCloud c;
  AddPlane(c, 30, 0.05, 0.0, 1);
  // a second plane at right angles: a corner, where undamped updates oscillate (§3.1.5)
  for (int i = 0; i < 30; ++i)
    for (int j = 1; j < 30; ++j)
      c.points.emplace_back(static_cast<float>(i * 0.05), 0.0f, static_cast<float>(j * 0.05));
  Finish(c);
  for (double gamma : {0.5, 1.0}) {
    ScaleSelectionConfig config;
    config.gamma = gamma;
    config.max_count = 7;
    std::vector<double> history;
    const auto r = SelectAt(c, {15 * 30 + 1}, config, &history);
    ASSERT_FALSE(history.empty());
    EXPECT_LE(history.size(), 7u);
    EXPECT_EQ(history.front(), 15.0);
    for (double k : history) {
      EXPECT_GE(k, config.k_min);
      EXPECT_LE(k, config.k_threshold);
    }
    EXPECT_EQ(r.points[0].iterations, history.size());
  }
}

TEST(SelectScales, ResultsAreDeterministic) {
  PointCloud c;
  AddSphere(c, 3000, 0.5, Eigen::Vector3f(0, 0, 0));
  Finish(c);
  const auto a = SelectAt(c, {1, 500, 2999});
  const auto b = SelectAt(c, {1, 500, 2999});
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.points[i].k, b.points[i].k);
    EXPECT_EQ(a.points[i].normal, b.points[i].normal);
  }
}

// Bad input: NaN points, too few points, duplicates, collinear, all coplanar, empty clouds.
TEST(SelectScalesBadInput, NaNQueryIsAStatusAndNaNNeighboursAreSkipped) {
  PointCloud c;
  AddPlane(c, 10, 0.1, 0.0, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points[0] = Eigen::Vector3f(nan, 0, 0);
  c.points[1] = Eigen::Vector3f(0, nan, nan);
  Finish(c);
  const auto r = SelectAt(c, {0, 55});
  EXPECT_EQ(r.points[0].status, ScaleStatus::kInvalidPoint);
  EXPECT_TRUE(std::isnan(r.points[0].normal.x()));
  EXPECT_TRUE(HasEigenvalues(r.points[1].status));
  EXPECT_LE(r.points[1].k, 98u);
  EXPECT_EQ(r.degenerate, 1u);
}

TEST(SelectScalesBadInput, TooFewPointsIsAStatus) {
  PointCloud c;
  AddPlane(c, 2, 0.1, 0.0, 1);  // 4 points < k_min
  Finish(c);
  const auto r = SelectAt(c, {0, 3});
  for (const auto& p : r.points) EXPECT_EQ(p.status, ScaleStatus::kTooFewNeighbors);
}

TEST(SelectScalesBadInput, DuplicatesAreAStatus) {
  PointCloud c;
  for (int i = 0; i < 40; ++i) c.points.emplace_back(1.0f, 2.0f, 3.0f);
  Finish(c);
  const auto r = SelectAt(c, {0, 39});
  for (const auto& p : r.points) EXPECT_EQ(p.status, ScaleStatus::kDuplicates);
}

TEST(SelectScalesBadInput, CollinearKeepsEigenvaluesWithoutANormal) {
  PointCloud c;
  AddLine(c, 100, 0.01, 0.0, 1, Eigen::Vector3f(0, 0, 0));
  Finish(c);
  const auto r = SelectAt(c, {50});
  EXPECT_EQ(r.points[0].status, ScaleStatus::kCollinear);
  EXPECT_GT(r.points[0].eigenvalues(2), 0.0);
  EXPECT_TRUE(std::isnan(r.points[0].normal.x()));
}

TEST(SelectScalesBadInput, ExactlyCoplanarPointsGrowToTheCap) {
  PointCloud c;
  AddPlane(c, 40, 0.01, 0.0, 1);
  Finish(c);
  ScaleSelectionConfig config;
  config.max_count = 20;
  const auto r = SelectAt(c, {20 * 40 + 20}, config);
  EXPECT_EQ(r.points[0].status, ScaleStatus::kConverged);
  EXPECT_GE(r.points[0].k, 290u);  // κ = 0: the bound allows any size, k_threshold decides
  EXPECT_NEAR(std::abs(r.points[0].normal.z()), 1.0f, 1e-5f);
}

TEST(SelectScalesBadInput, EmptyCloudAndBadQueriesAndBadConfig) {
  PointCloud empty;
  EXPECT_TRUE(SelectAt(empty, {}).points.empty());
  PointCloud c;
  AddPlane(c, 5, 0.1, 0.0, 1);
  Finish(c);
  EXPECT_THROW(SelectAt(c, {25}), std::invalid_argument);
  ScaleSelectionConfig bad;
  bad.k0 = 500;
  EXPECT_THROW(SelectAt(c, {0}, bad), std::invalid_argument);
  bad = {};
  bad.gamma = 0.0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

}  // namespace
}  // namespace facet::classify
