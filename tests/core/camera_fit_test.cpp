// FitCameraModel: an exact pinhole, Brown's radial terms, a non-central image refused with its RMS,
// unorganized and NaN-only clouds, NaN pixels skipped, the cloud's own intrinsics used (and wrong
// ones not), pixels behind the camera, a rotated VIEWPOINT, the cloud's own frame, the robust
// trimming of garbage ranges, the config's checks.
#include "facet/core/camera_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

namespace facet {
namespace {

CameraIntrinsics TestCamera(double k1 = 0.0, double k2 = 0.0) {
  CameraIntrinsics k;
  k.width = 176;
  k.height = 144;
  k.fx = 221.5;
  k.fy = 222.25;
  k.cx = 87.3;
  k.cy = 71.6;
  k.k1 = k1;
  k.k2 = k2;
  return k;
}

/// Every pixel's ray (through the lens model) at a random depth; `with_intrinsics`: the cloud keeps k.
PointCloud CloudOfCamera(const CameraIntrinsics& k, bool with_intrinsics, std::uint32_t seed = 1) {
  PointCloud c = PointCloud::Organized(k.width, k.height);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> depth(0.5, 6.0);
  for (std::uint32_t v = 0; v < k.height; ++v)
    for (std::uint32_t u = 0; u < k.width; ++u)
      c.points[c.Index(u, v)] = k.BackProjectDepth(u, v, depth(rng)).cast<float>();
  if (with_intrinsics) c.intrinsics = k;
  return c;
}

TEST(FitCameraModel, RecoversAnExactPinhole) {
  const CameraIntrinsics k = TestCamera();
  for (const bool radial : {false, true}) {
    CameraFitConfig config;
    config.radial = radial;
    const CameraFit fit = FitCameraModel(CloudOfCamera(k, false), config);
    ASSERT_EQ(fit.status, CameraFitStatus::kFitted) << fit.reason;
    EXPECT_NEAR(fit.intrinsics.fx, k.fx, 1e-3);
    EXPECT_NEAR(fit.intrinsics.fy, k.fy, 1e-3);
    EXPECT_NEAR(fit.intrinsics.cx, k.cx, 1e-3);
    EXPECT_NEAR(fit.intrinsics.cy, k.cy, 1e-3);
    EXPECT_NEAR(fit.gx, 0.0, 0.05);  // [px] at r² = 1, about 1.4 image widths off axis
    EXPECT_NEAR(fit.gy, 0.0, 0.05);
    EXPECT_LT(fit.rms_px, 1e-3);
    EXPECT_LT(fit.max_px, 1e-2);
    EXPECT_EQ(fit.samples, std::size_t{k.width} * k.height);
    EXPECT_EQ(fit.intrinsics.width, k.width);
  }
}

TEST(FitCameraModel, RecoversBrownsRadialTermsPerAxis) {
  // Barrel distortion of a wide ToF lens (k1 = -0.3: about 8 px at the corners).
  const CameraIntrinsics k = TestCamera(-0.3, 0.08);
  const PointCloud cloud = CloudOfCamera(k, false);
  const CameraFit radial = FitCameraModel(cloud);
  ASSERT_EQ(radial.status, CameraFitStatus::kFitted) << radial.reason;
  EXPECT_NEAR(radial.intrinsics.fx, k.fx, 1e-2);
  EXPECT_NEAR(radial.gx, k.fx * k.k1, 0.05);
  EXPECT_NEAR(radial.hx, k.fx * k.k2, 0.1);
  EXPECT_NEAR(radial.gy, k.fy * k.k1, 0.05);
  EXPECT_NEAR(radial.hy, k.fy * k.k2, 0.1);
  EXPECT_LT(radial.rms_px, 1e-3);
  // A pinhole cannot reproduce it: refused, with its RMS in the result and the reason.
  CameraFitConfig pinhole;
  pinhole.radial = false;
  const CameraFit refused = FitCameraModel(cloud, pinhole);
  EXPECT_EQ(refused.status, CameraFitStatus::kResidualTooLarge);
  EXPECT_FALSE(refused.ok());
  EXPECT_GT(refused.rms_px, pinhole.max_rms_px);
  EXPECT_NE(refused.reason.find("px RMS"), std::string::npos) << refused.reason;
}

TEST(FitCameraModel, RefusesANonCentralImageWithItsRms) {
  // The columns shuffled: organized, but no central projection maps the points to their pixels.
  const PointCloud cloud = CloudOfCamera(TestCamera(), false);
  PointCloud shuffled = cloud;
  std::vector<std::uint32_t> order(cloud.width);
  for (std::uint32_t u = 0; u < cloud.width; ++u) order[u] = u;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u)
      shuffled.points[shuffled.Index(u, v)] = cloud.At(order[u], v);
  const CameraFit fit = FitCameraModel(shuffled);
  EXPECT_EQ(fit.status, CameraFitStatus::kResidualTooLarge);
  EXPECT_GT(fit.rms_px, 10.0);
  EXPECT_EQ(fit.samples, cloud.size());
}

TEST(FitCameraModel, UnorganizedAndEmptyCloudsAreStatuses) {
  PointCloud flat = CloudOfCamera(TestCamera(), false);
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  EXPECT_EQ(FitCameraModel(flat).status, CameraFitStatus::kNotOrganized);
  PointCloud torn = CloudOfCamera(TestCamera(), false);
  torn.points.pop_back();  // width · height no longer the point count
  EXPECT_EQ(FitCameraModel(torn).status, CameraFitStatus::kNotOrganized);
  const PointCloud nan = PointCloud::Organized(40, 30);
  const CameraFit fit = FitCameraModel(nan);
  EXPECT_EQ(fit.status, CameraFitStatus::kTooFewSamples);
  EXPECT_FALSE(fit.reason.empty());
}

TEST(FitCameraModel, SkipsNanPixels) {
  const CameraIntrinsics k = TestCamera();
  PointCloud cloud = CloudOfCamera(k, false);
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < cloud.size(); i += 3) cloud.points[i] = nan;
  for (std::uint32_t u = 0; u < cloud.width; ++u) cloud.points[cloud.Index(u, 50)] = nan;
  const CameraFit fit = FitCameraModel(cloud);
  ASSERT_EQ(fit.status, CameraFitStatus::kFitted) << fit.reason;
  EXPECT_EQ(fit.samples, cloud.CountValid());
  EXPECT_NEAR(fit.intrinsics.fx, k.fx, 1e-3);
  EXPECT_NEAR(fit.intrinsics.cy, k.cy, 1e-3);
  EXPECT_LT(fit.rms_px, 1e-3);
}

TEST(FitCameraModel, UsesTheCloudsOwnIntrinsicsWhenTheyReproduceItsPixels) {
  const CameraIntrinsics k = TestCamera(-0.12, 0.03);
  const CameraFit given = FitCameraModel(CloudOfCamera(k, true));
  ASSERT_EQ(given.status, CameraFitStatus::kGiven) << given.reason;
  EXPECT_EQ(given.intrinsics.fx, k.fx);
  EXPECT_EQ(given.intrinsics.k1, k.k1);
  EXPECT_EQ(given.gx, k.fx * k.k1);
  EXPECT_LT(given.rms_px, 1e-3);
  // Wrong intrinsics (a 10 % focal error) are not trusted: the fit replaces them.
  PointCloud wrong = CloudOfCamera(k, true);
  wrong.intrinsics->fx *= 1.1;
  const CameraFit fitted = FitCameraModel(wrong);
  ASSERT_EQ(fitted.status, CameraFitStatus::kFitted) << fitted.reason;
  EXPECT_NEAR(fitted.intrinsics.fx, k.fx, 1e-2);
  // use_given = false fits even when the given ones are right.
  CameraFitConfig no_given;
  no_given.use_given = false;
  EXPECT_EQ(FitCameraModel(CloudOfCamera(k, true), no_given).status, CameraFitStatus::kFitted);
  // Tangential terms: projected with the full Brown model.
  CameraIntrinsics t = TestCamera(-0.05);
  t.p1 = 0.002;
  const CameraFit tangential = FitCameraModel(CloudOfCamera(t, true));
  ASSERT_EQ(tangential.status, CameraFitStatus::kGiven) << tangential.reason;
  EXPECT_TRUE(tangential.full_brown);
  EXPECT_LT(tangential.rms_px, 1e-3);
}

TEST(FitCameraModel, PixelsBehindTheCameraAndARotatedViewpoint) {
  const CameraIntrinsics k = TestCamera();
  PointCloud cloud = CloudOfCamera(k, false);
  // A VIEWPOINT with a half turn about x over points in the camera frame: the fit holds in the
  // cloud's own axes (about the sensor origin), and says so in T_frame_camera.
  cloud.sensor_pose = Pose3(Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0), Eigen::Vector3d::Zero());
  const CameraFit axes = FitCameraModel(cloud);
  ASSERT_EQ(axes.status, CameraFitStatus::kFitted) << axes.reason;
  EXPECT_LT(axes.T_frame_camera.rotation.vec().norm(), 1e-12);
  EXPECT_NEAR(axes.intrinsics.fx, k.fx, 1e-3);
  CameraFitConfig strict;
  strict.try_own_axes = false;
  const CameraFit behind = FitCameraModel(cloud, strict);
  EXPECT_EQ(behind.status, CameraFitStatus::kBehindCamera);
  EXPECT_NE(behind.reason.find("z <= 0"), std::string::npos) << behind.reason;
}

TEST(FitCameraModel, ConfigOutOfRangeNamesTheField) {
  const PointCloud cloud = CloudOfCamera(TestCamera(), false);
  auto expect_throw = [&](CameraFitConfig c, const std::string& field) {
    try {
      FitCameraModel(cloud, c);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_throw({.max_rms_px = 0.0}, "max_rms_px");
  expect_throw({.max_rms_px = std::numeric_limits<double>::quiet_NaN()}, "max_rms_px");
  expect_throw({.max_abs_px = -1.0}, "max_abs_px");
  expect_throw({.min_samples = 4}, "min_samples");
  expect_throw({.radial = false, .min_samples = 2}, "min_samples");
  EXPECT_EQ(FitCameraModel(cloud, {.radial = false, .min_samples = 3}).status, CameraFitStatus::kFitted);
}

/// A ToF export's garbage: every `step`-th pixel at 5 mm range with random x, y (far off its ray).
std::size_t Spoil(PointCloud& cloud, std::size_t step, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-1.0f, 1.0f);
  std::size_t spoiled = 0;
  for (std::size_t i = 0; i < cloud.size(); i += step, ++spoiled)
    cloud.points[i] = Eigen::Vector3f(coord(rng), coord(rng), 0.005f);
  return spoiled;
}

TEST(FitCameraModel, RobustTrimsGarbageRanges) {
  const CameraIntrinsics k = TestCamera(-0.12, 0.03);
  PointCloud cloud = CloudOfCamera(k, false);
  const std::size_t spoiled = Spoil(cloud, 40, 5);
  // Least squares on every sample is decided by the garbage: refused.
  const CameraFit plain = FitCameraModel(cloud);
  EXPECT_FALSE(plain.ok());
  EXPECT_EQ(plain.trimmed, 0u);
  const CameraFit robust = FitCameraModel(cloud, {.robust = true});
  ASSERT_EQ(robust.status, CameraFitStatus::kFitted) << robust.reason;
  EXPECT_NEAR(robust.intrinsics.fx, k.fx, 1e-2);
  EXPECT_NEAR(robust.intrinsics.cy, k.cy, 1e-2);
  EXPECT_NEAR(robust.gx, k.fx * k.k1, 0.05);
  EXPECT_NEAR(robust.gy, k.fy * k.k1, 0.05);
  EXPECT_LT(robust.rms_px, 1e-3);
  EXPECT_GE(robust.trimmed, spoiled);
  EXPECT_LT(robust.trimmed, spoiled + cloud.size() / 100);
  EXPECT_EQ(robust.samples + robust.trimmed, cloud.CountValid());
  // The cloud's own intrinsics are measured on what a robust round keeps: used despite the garbage.
  PointCloud with = cloud;
  with.intrinsics = k;
  EXPECT_EQ(FitCameraModel(with, {.robust = true}).status, CameraFitStatus::kGiven);
  EXPECT_EQ(FitCameraModel(with).status, CameraFitStatus::kResidualTooLarge);
  // Half the image garbage: more than 10 % off any model, no camera is claimed.
  Spoil(cloud, 2, 6);
  const CameraFit half = FitCameraModel(cloud, {.robust = true});
  EXPECT_EQ(half.status, CameraFitStatus::kResidualTooLarge);
  EXPECT_NE(half.reason.find("90 %"), std::string::npos) << half.reason;
}

TEST(FitCameraModel, RobustLeavesOutPixelsBehindTheCamera) {
  const CameraIntrinsics k = TestCamera();
  PointCloud cloud = CloudOfCamera(k, false);
  std::size_t behind = 0;
  for (std::size_t i = 7; i < cloud.size(); i += 101, ++behind) cloud.points[i].z() = -cloud.points[i].z();
  EXPECT_EQ(FitCameraModel(cloud).status, CameraFitStatus::kBehindCamera);
  const CameraFit robust = FitCameraModel(cloud, {.radial = false, .robust = true});
  ASSERT_EQ(robust.status, CameraFitStatus::kFitted) << robust.reason;
  EXPECT_EQ(robust.samples + robust.trimmed, cloud.CountValid() - behind);
  EXPECT_NEAR(robust.intrinsics.fx, k.fx, 1e-3);
  EXPECT_NEAR(robust.intrinsics.cx, k.cx, 1e-3);
}

TEST(FitCameraModel, TheCloudsOwnFrameIgnoresTheSensorPose) {
  // A VIEWPOINT 30 cm beside the camera that took the points: no central projection about it.
  const CameraIntrinsics k = TestCamera();
  PointCloud cloud = CloudOfCamera(k, false);
  cloud.sensor_pose = Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.3, 0.0, 0.0));
  EXPECT_EQ(FitCameraModel(cloud).status, CameraFitStatus::kResidualTooLarge);
  const CameraFit own = FitCameraModel(cloud, {.use_sensor_pose = false});
  ASSERT_EQ(own.status, CameraFitStatus::kFitted) << own.reason;
  EXPECT_EQ(own.T_frame_camera.translation, Eigen::Vector3d::Zero());
  EXPECT_NEAR(own.intrinsics.fx, k.fx, 1e-3);
  EXPECT_NEAR(own.intrinsics.cx, k.cx, 1e-3);
}

}  // namespace
}  // namespace facet
