#include "facet/classify/noise_constants.hpp"

#include <gtest/gtest.h>

#include <random>

#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

TEST(FitNoiseConstants, RansacIgnoresOutliersThatBiasLeastSquares) {
  // Rows generated from known constants d1 = 1.5, d2 = 3, then 30 % of the radii corrupted.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  NoiseConstantsSystem s;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d row(u(rng) * 1e-3, u(rng) * 1e-4);
    s.rows.push_back(row);
    const double r = std::cbrt(row.dot(Eigen::Vector2d(1.5, 3.0)));
    s.radii.push_back(i % 10 < 3 ? r * (1.0 + u(rng)) : r);  // outliers 1.5–3 × too large
  }
  const NoiseConstantsResult r = FitNoiseConstants(s, {});
  ASSERT_TRUE(r.ransac.valid);
  EXPECT_NEAR(r.ransac.d1, 1.5, 1e-6);
  EXPECT_NEAR(r.ransac.d2, 3.0, 1e-5);
  EXPECT_GE(r.ransac.inliers, 140u);
  ASSERT_TRUE(r.least_squares.valid);
  EXPECT_GT(std::abs(r.least_squares.d1 - 1.5) + std::abs(r.least_squares.d2 - 3.0), 0.1);
  EXPECT_FALSE(FitNoiseConstants(NoiseConstantsSystem{}, {}).ransac.valid);
}

TEST(BuildNoiseConstantsSystem, NoisySphereWithKnownNormalsGivesUsableRows) {
  PointCloud c;
  testing::AddSphere(c, 6000, 0.5, Eigen::Vector3f::Zero());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.002);
  for (auto& p : c.points) {
    const Eigen::Vector3f dir = p.normalized();
    c.normals.push_back(dir);
    p += static_cast<float>(n(rng)) * dir;
  }
  testing::Finish(c);
  const search::KdTree tree(c);
  std::vector<std::size_t> queries;
  for (std::size_t i = 0; i < c.size(); i += 60) queries.push_back(i);
  NoiseConstantsConfig config;
  config.selection.assumed_range_m = 2.0;
  const NoiseConstantsSystem s = BuildNoiseConstantsSystem(c, tree, queries, config);
  ASSERT_GT(s.rows.size(), queries.size() / 2);
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    EXPECT_TRUE(s.rows[i].allFinite());
    EXPECT_GT(s.radii[i], 0.0);
  }
  const NoiseConstantsResult r = FitNoiseConstants(s, config);
  ASSERT_TRUE(r.ransac.valid);
  EXPECT_GE(r.ransac.inliers, r.least_squares.inliers);
  PointCloud no_normals = c;
  no_normals.normals.clear();
  EXPECT_THROW(BuildNoiseConstantsSystem(no_normals, tree, queries, config), std::invalid_argument);
}

}  // namespace
}  // namespace facet::classify
