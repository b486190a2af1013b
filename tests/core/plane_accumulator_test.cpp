#include "facet/core/plane_accumulator.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace facet {
namespace {

std::vector<Eigen::Vector3d> NoisyPlanePoints(const Plane& plane, int n, double sigma, std::mt19937& rng,
                                              const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const Eigen::Vector3d a = plane.normal.unitOrthogonal();
  const Eigen::Vector3d b = plane.normal.cross(a);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i)
    pts.push_back(offset - plane.d * plane.normal + u(rng) * a + u(rng) * b + noise(rng) * plane.normal);
  return pts;
}

// Brute-force oracle: two-pass covariance.
Eigen::Matrix3d BruteCovariance(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) c += (p - mean) * (p - mean).transpose();
  return c / static_cast<double>(pts.size());
}

TEST(PlaneAccumulator, MatchesTwoPassOracleAndRecoversPlane) {
  std::mt19937 rng(1);
  const Plane truth = Plane::FromPointNormal({0.2, 0.1, 3.0}, {0.1, -0.3, 1.0});
  const auto pts = NoisyPlanePoints(truth, 5000, 0.005, rng);
  PlaneAccumulator acc;
  for (const auto& p : pts) acc.Add(p);
  EXPECT_TRUE(acc.Covariance().isApprox(BruteCovariance(pts), 1e-9));
  const PlaneFit fit = acc.Fit();
  ASSERT_TRUE(fit.valid);
  EXPECT_LT(fit.plane.AngleTo(truth.FacingViewpoint(fit.centroid + fit.plane.normal)), 0.01);
  EXPECT_NEAR(fit.mse, 0.005 * 0.005, 0.3 * 0.005 * 0.005);
  EXPECT_NEAR(std::abs(truth.SignedDistance(fit.centroid)), 0.0, 1e-3);
}

TEST(PlaneAccumulator, FarFromOriginStaysAccurateWithLocalOrigin) {
  std::mt19937 rng(2);
  const Eigen::Vector3d utm(512345.0, 5412345.0, 300.0);
  const Plane truth = Plane::FromPointNormal(Eigen::Vector3d::Zero(), {0.0, 0.0, 1.0});
  const auto pts = NoisyPlanePoints(truth, 2000, 0.01, rng, utm);
  PlaneAccumulator acc(utm);
  for (const auto& p : pts) acc.Add(p);
  const PlaneFit fit = acc.Fit();
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.mse, 1e-4, 3e-5);
  EXPECT_GT(std::abs(fit.plane.normal.z()), 0.999);
}

TEST(PlaneAccumulator, MergeAcrossOriginsEqualsSingleAccumulator) {
  std::mt19937 rng(3);
  const auto pts = NoisyPlanePoints(Plane::FromPointNormal({0, 0, 1}, {1, 1, 1}), 400, 0.02, rng);
  PlaneAccumulator all, a({1.0, 2.0, 3.0}), b({-5.0, 0.0, 7.0});
  for (std::size_t i = 0; i < pts.size(); ++i) {
    all.Add(pts[i]);
    (i % 3 == 0 ? a : b).Add(pts[i]);
  }
  a += b;
  EXPECT_EQ(a.count(), all.count());
  EXPECT_TRUE(a.Centroid().isApprox(all.Centroid(), 1e-12));
  EXPECT_TRUE(a.Covariance().isApprox(all.Covariance(), 1e-9));
}

TEST(PlaneAccumulator, RemoveUndoesAddAndMseWithDoesNotChangeState) {
  PlaneAccumulator acc;
  for (int i = 0; i < 10; ++i) acc.Add({i * 0.1, (i * 7 % 10) * 0.1, 0.0});
  const double before = acc.Fit().mse;
  const double with = acc.MseWith({0.5, 0.5, 1.0});
  EXPECT_GT(with, before);
  EXPECT_EQ(acc.count(), 10u);
  acc.Add({0.5, 0.5, 1.0});
  EXPECT_NEAR(acc.Fit().mse, with, 1e-12);
  acc.Remove({0.5, 0.5, 1.0});
  EXPECT_NEAR(acc.Fit().mse, before, 1e-12);
}

TEST(PlaneAccumulator, DegenerateSetsAreInvalidNotErrors) {
  PlaneAccumulator acc;
  EXPECT_FALSE(acc.Fit().valid);
  acc.Add({0, 0, 0});
  acc.Add({1, 1, 1});
  EXPECT_FALSE(acc.Fit().valid);
  for (int i = 0; i < 10; ++i) acc.Add({i * 1.0, i * 1.0, i * 1.0});  // collinear
  EXPECT_FALSE(acc.Fit().valid);
  PlaneAccumulator same;
  for (int i = 0; i < 10; ++i) same.Add({2, 2, 2});  // coincident
  EXPECT_FALSE(same.Fit().valid);
}

TEST(PlaneAccumulator, AxisAlignedLineIsInvalidDespiteEigenSolverRounding) {
  // Eigen's direct 3×3 solver puts λ2 at ~4e-9·λ3 for exactly collinear points: the degeneracy
  // test must not read that as a (very thin) plane.
  for (int start = 0; start < 20; ++start) {
    PlaneAccumulator acc(Eigen::Vector3d(start * 0.01, 0.0, 1.0));
    for (int i = start; i < start + 16; ++i) acc.Add({static_cast<float>(i) * 0.01f, 0.0, 1.0});
    EXPECT_FALSE(acc.Fit().valid) << start;
  }
  PlaneAccumulator thin;  // a real plane of aspect 1 : 100 stays valid
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 2; ++j) thin.Add({i * 0.01, j * 0.01, 1.0});
  EXPECT_TRUE(thin.Fit().valid);
}

TEST(PlaneAccumulator, SpansAPlaneIsFitsRule) {
  EXPECT_TRUE(SpansAPlane({0.0, 1.0, 1.0}));
  EXPECT_FALSE(SpansAPlane({0.0, 0.0, 1.0}));  // a line
  EXPECT_FALSE(SpansAPlane({0.0, 0.0, 0.0}));  // coincident points
  EXPECT_FALSE(SpansAPlane({0.0, 1e-7, 1.0}));  // λ2 below 1e-7 of Σλ ...
  EXPECT_TRUE(SpansAPlane({0.0, 2e-7, 1.0}));   // ... and above it
  // The floor 1e-300 of Σλ: λ2 = 5e-308 is above 1e-7 · Σλ (a subnormal 5e-315) but not above
  // 1e-7 · 1e-300.
  EXPECT_FALSE(SpansAPlane({0.0, 5e-308, 0.0}));
  EXPECT_TRUE(SpansAPlane({0.0, 2e-307, 0.0}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(SpansAPlane({0.0, nan, 1.0}));
  EXPECT_FALSE(SpansAPlane({nan, 1.0, 1.0}));  // a NaN sum
  // Fit's validity is the predicate of its eigenvalues.
  PlaneAccumulator square, line;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) square.Add({i * 0.1, j * 0.1, 0.0});
  for (int i = 0; i < 25; ++i) line.Add({i * 0.1, i * 0.2, 1.0});
  for (const PlaneAccumulator* a : {&square, &line}) {
    const PlaneFit fit = a->Fit();
    EXPECT_EQ(fit.valid, SpansAPlane(fit.eigenvalues));
  }
  EXPECT_TRUE(square.Fit().valid);
  EXPECT_FALSE(line.Fit().valid);
}

TEST(Plane, FromPointsRejectsCollinear) {
  EXPECT_FALSE(Plane::FromPoints({0, 0, 0}, {1, 1, 1}, {2, 2, 2}).has_value());
  const auto p = Plane::FromPoints({0, 0, 1}, {1, 0, 1}, {0, 1, 1});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->SignedDistance({5, 5, 3}), 2.0, 1e-12);
}

}  // namespace
}  // namespace facet
