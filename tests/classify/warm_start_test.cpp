// ScaleSelectionConfig::warm_start: eq. 20 started from the previous query's k (a neighbour's)
// instead of k0. Not the cold start's results, so the tests check what it must keep: fewer
// iterations on dense queries, the plane's normals and the curvature's effect on the support,
// determinism and independence of the list's order, and the cold start where queries lie apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "facet/classify/scale_selection.hpp"
#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

constexpr int kWarmPlaneSide = 60;
constexpr std::size_t kWarmSpherePoints = 3000;

/// A noisy plane (60 × 60, 1 cm) and, apart from it, a sphere of high curvature at about the same
/// spacing (3000 points on r = 0.15 m: ~1 cm).
PointCloud WarmStartScene() {
  PointCloud c;
  testing::AddPlane(c, kWarmPlaneSide, 0.01, 0.002, 7);
  testing::AddSphere(c, static_cast<int>(kWarmSpherePoints), 0.15, Eigen::Vector3f(3.0f, 0.0f, 0.0f));
  testing::Finish(c);
  c.sensor_pose.translation = Eigen::Vector3d(0.3, 0.3, 5.0);
  return c;
}

ScaleSelectionConfig WarmConfig(bool warm) {
  ScaleSelectionConfig config;
  config.assumed_range_m = 5.0;
  config.warm_start = warm;
  return config;
}

void ExpectSameScale(const PointScale& a, const PointScale& b, std::size_t i) {
  ASSERT_EQ(a.status, b.status) << i;
  ASSERT_EQ(a.k, b.k) << i;
  ASSERT_EQ(a.iterations, b.iterations) << i;
  ASSERT_EQ(a.radius_m, b.radius_m) << i;
  ASSERT_EQ(a.eigenvalues, b.eigenvalues) << i;
  if (a.status == ScaleStatus::kConverged || a.status == ScaleStatus::kMaxIterations) {
    ASSERT_EQ(a.normal, b.normal) << i;
  }
}

TEST(WarmStart, DenseQueriesNeedFewerIterationsAndKeepNormalsAndTheCurvaturesEffect) {
  const PointCloud c = WarmStartScene();
  const ScaleSelectionResult cold = SelectScales(c, WarmConfig(false));
  const ScaleSelectionResult warm = SelectScales(c, WarmConfig(true));
  const std::size_t plane = static_cast<std::size_t>(kWarmPlaneSide) * kWarmPlaneSide;
  std::size_t cold_iterations = 0, warm_iterations = 0;
  double plane_k = 0, sphere_k = 0, cos_sum = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const PointScale& w = warm.points[i];
    ASSERT_EQ(HasEigenvalues(w.status), HasEigenvalues(cold.points[i].status)) << i;
    ASSERT_TRUE(HasEigenvalues(w.status)) << i << " " << ToString(w.status);
    ASSERT_GE(w.k, 6u);
    ASSERT_LE(w.k, 300u);
    cold_iterations += cold.points[i].iterations;
    warm_iterations += w.iterations;
    if (i < plane) {
      plane_k += w.k;
      cos_sum += w.normal.z();  // turned towards the sensor above
    } else {
      sphere_k += w.k;
    }
  }
  EXPECT_LT(warm_iterations, cold_iterations);
  EXPECT_GT(cos_sum / static_cast<double>(plane), std::cos(5.0 * std::numbers::pi / 180.0));
  // As the cold start (SelectScales.HighCurvatureGetsASmallerSupport…): curvature shrinks r*.
  EXPECT_LT(sphere_k / static_cast<double>(kWarmSpherePoints), 0.5 * plane_k / static_cast<double>(plane));
}

TEST(WarmStart, IsDeterministicAndIndependentOfTheListsOrder) {
  const PointCloud c = WarmStartScene();
  const ScaleSelectionResult all = SelectScales(c, WarmConfig(true));
  const ScaleSelectionResult again = SelectScales(c, WarmConfig(true));
  std::vector<std::size_t> reversed(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) reversed[i] = c.size() - 1 - i;
  const ScaleSelectionResult back = SelectScales(c, reversed, WarmConfig(true));
  for (std::size_t i = 0; i < c.size(); ++i) {
    ExpectSameScale(all.points[i], again.points[i], i);
    ExpectSameScale(all.points[i], back.points[c.size() - 1 - i], i);
  }
}

TEST(WarmStart, QueriesFartherApartThanTheirFirstNeighboursStartCold) {
  // Every 10th row and column of the plane: the other queries lie 0.1 m apart, beyond each one's
  // 16 nearest (within ~2.5 cm), so no query has a neighbouring predecessor: the cold start's results.
  const PointCloud c = WarmStartScene();
  std::vector<std::size_t> queries;
  for (int i = 5; i < kWarmPlaneSide; i += 10)
    for (int j = 5; j < kWarmPlaneSide; j += 10)
      queries.push_back(static_cast<std::size_t>(i * kWarmPlaneSide + j));
  const ScaleSelectionResult cold = SelectScales(c, queries, WarmConfig(false));
  const ScaleSelectionResult warm = SelectScales(c, queries, WarmConfig(true));
  for (std::size_t q = 0; q < queries.size(); ++q) ExpectSameScale(cold.points[q], warm.points[q], q);
}

}  // namespace
}  // namespace facet::classify
