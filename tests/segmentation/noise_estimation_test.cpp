// EstimateRangeNoise: σ(r) recovered from fronto-parallel planes with known noise (organized and
// unorganized), from the simulator's SR-3000, a floor on noiseless data, and bad input.
#include "facet/segmentation/noise_estimation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "facet/sensor/noise.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet {
namespace {

double TrueSigma(double z) { return 0.002 + 0.003 * z; }

struct View {
  std::uint32_t width = 320;
  std::uint32_t height = 240;
  double focal_px = 600.0;  ///< narrow: range within 5 % of z
  double noise_scale = 1.0;
};

// Five fronto-parallel planes at z = 1..5 m (one band of columns each), noise
// N(0, noise_scale·TrueSigma(z)) along z (along each plane's normal and nearly along the ray).
PointCloud Staircase(std::uint64_t seed, const View& view = {}) {
  PointCloud c;
  c.width = view.width;
  c.height = view.height;
  c.points.resize(c.width * c.height);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const std::uint32_t band = view.width / 5;
  for (std::uint32_t v = 0; v < c.height; ++v)
    for (std::uint32_t u = 0; u < c.width; ++u) {
      const double z = 1.0 + static_cast<double>(u / band);
      const double x = (u - 0.5 * (view.width - 1)) / view.focal_px * z;
      const double y = (v - 0.5 * (view.height - 1)) / view.focal_px * z;
      const double noisy_z = z + view.noise_scale * TrueSigma(z) * n01(rng);
      c.points[v * c.width + u] = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(noisy_z));
    }
  return c;
}

TEST(NoiseEstimation, RecoversKnownNoiseOnOrganizedPlanes) {
  const NoiseEstimate e = EstimateRangeNoise(Staircase(3));
  ASSERT_TRUE(e.valid);
  ASSERT_FALSE(e.bins.empty());
  for (const NoiseBin& b : e.bins) {
    const double truth = TrueSigma(b.range_m);  // range ≈ z on these narrow views
    EXPECT_NEAR(b.sigma_m, truth, 0.2 * truth) << "bin at " << b.range_m << " m";
  }
  for (double r : {1.5, 3.0, 4.5}) EXPECT_NEAR(e.model.Sigma(r), TrueSigma(r), 0.2 * TrueSigma(r)) << r;
}

TEST(NoiseEstimation, RecoversKnownNoiseOnUnorganizedPoints) {
  // Sparser and less noisy than above: a kNN patch must be wide against the noise (laser-like).
  View view;
  view.width = 160;
  view.height = 120;
  view.focal_px = 300.0;
  view.noise_scale = 0.3;
  PointCloud c = Staircase(4, view);
  c.width = static_cast<std::uint32_t>(c.size());
  c.height = 1;
  const NoiseEstimate e = EstimateRangeNoise(c);
  ASSERT_TRUE(e.valid);
  for (double r : {1.5, 3.0, 4.5})
    EXPECT_NEAR(e.model.Sigma(r), 0.3 * TrueSigma(r), 0.25 * 0.3 * TrueSigma(r)) << r;
}

TEST(NoiseEstimation, SimulatedTimeOfFlightCameraIsBoundedByItsRangeNoise) {
  const sensor::ThreeWallsConfig scene;
  const sensor::RayCaster caster(sensor::MakeThreeWalls(scene));
  const sensor::RangeCameraConfig camera = sensor::Sr3000Camera();
  const PointCloud cloud =
      sensor::SimulateRangeCamera(caster, camera, sensor::CameraPose(sensor::ThreeWallsPath(scene, 1)[0]), 5);
  const NoiseEstimate e = EstimateRangeNoise(cloud);
  ASSERT_TRUE(e.valid);
  for (const NoiseBin& b : e.bins) {
    // Noise is along the ray; its component along a wall's normal is σ·cos(incidence) <= σ.
    const double along_ray = sensor::NoiseSigma(camera.noise, b.range_m);
    EXPECT_LE(b.sigma_m, 1.25 * along_ray) << b.range_m;
    EXPECT_GE(b.sigma_m, 0.4 * along_ray) << b.range_m;
  }
}

TEST(NoiseEstimation, NoiselessDataGetsTheFloor) {
  NoiseEstimationConfig config;
  View noiseless;
  noiseless.noise_scale = 0.0;
  const NoiseEstimate e = EstimateRangeNoise(Staircase(1, noiseless), config);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.model.Sigma(3.0), config.min_sigma_m, 1e-4);
}

TEST(NoiseEstimation, TooLittleDataIsReportedNotGuessed) {
  EXPECT_FALSE(EstimateRangeNoise(PointCloud{}).valid);
  PointCloud nan;
  nan.width = 16;
  nan.height = 16;
  nan.points.assign(256, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(EstimateRangeNoise(nan).valid);
  PointCloud line;
  for (int i = 0; i < 500; ++i) line.points.emplace_back(static_cast<float>(i) * 0.01f, 0.0f, 1.0f);
  line.width = 500;
  EXPECT_FALSE(EstimateRangeNoise(line).valid) << "collinear points define no plane";
}

TEST(NoiseEstimation, RejectsBadConfig) {
  NoiseEstimationConfig c;
  c.patch_px = 2;
  EXPECT_THROW(EstimateRangeNoise(Staircase(1), c), std::invalid_argument);
  c = {};
  c.min_sigma_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(EstimateRangeNoise(Staircase(1), c), std::invalid_argument);
  c = {};
  c.range_bins = 0;
  EXPECT_THROW(EstimateRangeNoise(Staircase(1), c), std::invalid_argument);
}

}  // namespace
}  // namespace facet
