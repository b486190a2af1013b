#include "facet/classify/noise_constants.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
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
  std::vector<std::size_t> queries;
  for (std::size_t i = 0; i < c.size(); i += 60) queries.push_back(i);
  NoiseConstantsConfig config;
  config.selection.assumed_range_m = 2.0;
  const NoiseConstantsSystem s = BuildNoiseConstantsSystem(c, queries, config);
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
  EXPECT_THROW(BuildNoiseConstantsSystem(no_normals, queries, config), std::invalid_argument);
}

// A laser frame of the simulated field with a fence, its true normals attached (seed 002 §3.1.4's
// calibration scene: every point on a surface of known orientation).
PointCloud FieldFrameWithTrueNormals(std::uint64_t layout_seed) {
  sensor::FieldRowsConfig scene;
  scene.layout_seed = layout_seed;
  scene.fence_posts = 9;
  const sensor::RayCaster caster(sensor::MakeFieldRows(scene));
  sensor::Laser3DConfig laser;
  laser.scan.true_normals = true;
  return sensor::SimulateLaser3D(caster, laser, sensor::FieldRowsPath(scene, 1).front(), layout_seed);
}

// Median of |r(d1, d2) − r_i| / r_i over a system's rows (r from eq. 19's row).
double MedianRadiusError(const NoiseConstantsSystem& s, double d1, double d2) {
  std::vector<double> e;
  for (std::size_t i = 0; i < s.rows.size(); ++i)
    e.push_back(std::abs(std::cbrt(s.rows[i].dot(Eigen::Vector2d(d1, d2))) - s.radii[i]) / s.radii[i]);
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

// Calibrated on one plant layout, RANSAC's constants predict the best supports of another layout
// better than the paper's d1 = 1, d2 = 4 (what the fit is for), whatever the sample size. The
// constants themselves vary a lot between samples (docs/classification.md), so only that is asserted.
TEST(CalibrateNoiseConstants, ConstantsFromOneFieldLayoutPredictAnother) {
  const PointCloud calibration = FieldFrameWithTrueNormals(1), test = FieldFrameWithTrueNormals(2);
  NoiseConstantsConfig config;
  const NoiseConstantsSystem held_out = BuildNoiseConstantsSystem(test, 1000, config);
  ASSERT_GT(held_out.rows.size(), 900u);
  const double paper_error = MedianRadiusError(held_out, config.selection.d1, config.selection.d2);
  for (const std::size_t queries : {400u, 1000u}) {
    const NoiseConstantsSystem s = BuildNoiseConstantsSystem(calibration, queries, config);
    ASSERT_GT(s.rows.size(), queries * 9 / 10);
    const NoiseConstantsResult r = FitNoiseConstants(s, config);
    ASSERT_TRUE(r.ransac.valid);
    EXPECT_GE(r.ransac.d1, 0.0);
    EXPECT_GE(r.ransac.d2, 0.0);
    const double fitted_error = MedianRadiusError(held_out, r.ransac.d1, r.ransac.d2);
    std::cout << "[ calibrate ] " << queries << " queries: RANSAC d1 " << r.ransac.d1 << " d2 " << r.ransac.d2 << " ("
              << r.ransac.inliers << " of " << s.rows.size() << " rows), least squares d1 " << r.least_squares.d1
              << " d2 " << r.least_squares.d2 << "; median radius error on another layout: paper's " << paper_error
              << ", fitted " << fitted_error << "\n";
    EXPECT_LT(fitted_error, paper_error) << queries;
  }
}

}  // namespace
}  // namespace facet::classify
