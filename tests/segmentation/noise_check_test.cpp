// CheckNoiseModel: a model fitting the cloud passes, one several times below its noise is reported,
// too little data gives no verdict, a bad config is refused.
#include "facet/segmentation/noise_check.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace facet {
namespace {

// A fronto-parallel wall at z = 2.5 m, 240×180 px, noise N(0, σ) along z.
PointCloud Wall(double sigma_m, std::uint64_t seed) {
  PointCloud c;
  c.width = 240;
  c.height = 180;
  c.points.resize(c.width * c.height);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::uint32_t v = 0; v < c.height; ++v)
    for (std::uint32_t u = 0; u < c.width; ++u) {
      const double z = 2.5 + sigma_m * n01(rng);
      c.points[v * c.width + u] = Eigen::Vector3f(static_cast<float>((u - 120.0) / 500.0 * z),
                                                  static_cast<float>((v - 90.0) / 500.0 * z), static_cast<float>(z));
    }
  return c;
}

TEST(NoiseModelCheck, AFittingModelPassesAndOneFourTimesTooSmallIsReported) {
  const PointCloud cloud = Wall(0.02, 7);
  const RangeNoiseModel right{0.02, 0.0, 0.0};
  const NoiseModelCheck ok = CheckNoiseModel(cloud, right);
  ASSERT_TRUE(ok.valid);
  EXPECT_NEAR(ok.ratio, 1.0, 0.2);
  EXPECT_NEAR(ok.range_m, 2.5, 0.1);
  EXPECT_NEAR(ok.model_sigma_m, 0.02, 1e-12);
  EXPECT_FALSE(ok.underestimates);

  const RangeNoiseModel small{0.005, 0.0, 0.0};
  const NoiseModelCheck bad = CheckNoiseModel(cloud, small);
  ASSERT_TRUE(bad.valid);
  EXPECT_NEAR(bad.ratio, 4.0, 0.8);
  EXPECT_NEAR(bad.cloud_sigma_m, 0.02, 0.004);
  EXPECT_TRUE(bad.underestimates);

  // A model above the cloud's noise is not judged (the estimate reads low on oblique surfaces).
  EXPECT_FALSE(CheckNoiseModel(cloud, RangeNoiseModel{0.08, 0.0, 0.0}).underestimates);
}

TEST(NoiseModelCheck, TooLittleDataGivesNoVerdictAndBadConfigIsRefused) {
  const NoiseModelCheck none = CheckNoiseModel(PointCloud{}, RangeNoiseModel::Kinect());
  EXPECT_FALSE(none.valid);
  EXPECT_FALSE(none.underestimates);
  NoiseModelCheckConfig config;
  config.tolerance = 1.0;
  EXPECT_THROW(CheckNoiseModel(Wall(0.01, 1), RangeNoiseModel::Kinect(), config), std::invalid_argument);
  EXPECT_THROW(CheckNoiseModel(Wall(0.01, 1), RangeNoiseModel{0.0, 0.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace facet
