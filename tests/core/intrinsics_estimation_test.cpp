#include "facet/core/intrinsics_estimation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "facet/core/camera_fit.hpp"

namespace facet {
namespace {

PointCloud FromCamera(const CameraIntrinsics& k, std::uint32_t seed) {
  PointCloud c = PointCloud::Organized(k.width, k.height);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> depth(0.5, 6.0);
  std::bernoulli_distribution valid(0.7);
  for (std::uint32_t v = 0; v < k.height; ++v)
    for (std::uint32_t u = 0; u < k.width; ++u)
      if (valid(rng)) c.points[c.Index(u, v)] = k.BackProjectDepth(u, v, depth(rng)).cast<float>();
  return c;
}

TEST(EstimatePinholeIntrinsics, RecoversTheCamera) {
  CameraIntrinsics k;
  k.width = 160;
  k.height = 120;
  k.fx = 131.25;
  k.fy = 130.5;
  k.cx = 79.2;
  k.cy = 61.7;
  const auto e = EstimatePinholeIntrinsics(FromCamera(k, 1));
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->intrinsics.fx, k.fx, 1e-3);
  EXPECT_NEAR(e->intrinsics.fy, k.fy, 1e-3);
  EXPECT_NEAR(e->intrinsics.cx, k.cx, 1e-3);
  EXPECT_NEAR(e->intrinsics.cy, k.cy, 1e-3);
  EXPECT_LT(e->rms_px, 1e-3);
  EXPECT_EQ(e->intrinsics.width, 160u);
}

TEST(EstimatePinholeIntrinsics, AFewGarbagePointsDoNotDecideTheFit) {
  // A ToF export with some near-zero depths: their x/z, y/z are far off the projection.
  CameraIntrinsics k;
  k.width = 176;
  k.height = 144;
  k.fx = 250.0;
  k.fy = 250.0;
  k.cx = 87.5;
  k.cy = 71.5;
  PointCloud c = FromCamera(k, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  std::size_t spoiled = 0;
  for (std::size_t i = 0; i < c.size(); i += 40) {
    c.points[i] = Eigen::Vector3f(static_cast<float>(coord(rng)), static_cast<float>(coord(rng)), 0.005f);
    ++spoiled;
  }
  ASSERT_GT(spoiled, 500u);
  const auto e = EstimatePinholeIntrinsics(c);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->intrinsics.fx, k.fx, 1e-3);
  EXPECT_NEAR(e->intrinsics.cx, k.cx, 1e-3);
  EXPECT_NEAR(e->intrinsics.cy, k.cy, 1e-3);
  EXPECT_LT(e->points, c.CountValid());
  // Half the image garbage: no camera is claimed.
  for (std::size_t i = 0; i < c.size(); i += 2)
    c.points[i] = Eigen::Vector3f(static_cast<float>(coord(rng)), static_cast<float>(coord(rng)), 0.005f);
  EXPECT_FALSE(EstimatePinholeIntrinsics(c).has_value());
}

TEST(EstimatePinholeIntrinsics, RefusesCloudsThatAreNoPinholeImage) {
  PointCloud c = PointCloud::Organized(40, 30);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> any(-3.0f, 3.0f);
  for (auto& p : c.points) p = {any(rng), any(rng), 1.0f + std::abs(any(rng))};
  EXPECT_FALSE(EstimatePinholeIntrinsics(c).has_value());
  EXPECT_FALSE(EstimatePinholeIntrinsics(PointCloud::Organized(40, 30)).has_value());  // all invalid
  EXPECT_FALSE(EstimatePinholeIntrinsics(PointCloud::Unorganized(500)).has_value());
}

TEST(EstimatePinholeIntrinsics, RefusesAMirroredImageThatFitCameraModelFits) {
  CameraIntrinsics k;
  k.width = 160;
  k.height = 120;
  k.fx = k.fy = 131.25;
  k.cx = 79.2;
  k.cy = 61.7;
  const PointCloud c = FromCamera(k, 4);
  PointCloud mirrored = c;
  for (std::uint32_t v = 0; v < c.height; ++v)
    for (std::uint32_t u = 0; u < c.width; ++u) mirrored.points[c.Index(u, v)] = c.At(c.width - 1 - u, v);
  EXPECT_FALSE(EstimatePinholeIntrinsics(mirrored).has_value());
  const CameraFit fit = FitCameraModel(mirrored, {.radial = false, .use_given = false, .robust = true});
  ASSERT_EQ(fit.status, CameraFitStatus::kFitted) << fit.reason;
  EXPECT_NEAR(fit.intrinsics.fx, -k.fx, 1e-3);
  EXPECT_NEAR(fit.intrinsics.cx, double(k.width - 1) - k.cx, 1e-3);
}

}  // namespace
}  // namespace facet
