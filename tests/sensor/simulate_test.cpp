#include "facet/sensor/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "facet/sensor/scenes.hpp"

namespace facet::sensor {
namespace {

using V3 = Eigen::Vector3d;

std::uint32_t Truth(const PointCloud& cloud, const char* field, std::size_t i) {
  return static_cast<std::uint32_t>(cloud.FindExtra(field)->values[i]);
}

RangeCameraConfig NoiselessSr3000() {
  RangeCameraConfig config = Sr3000Camera();
  config.noise = Noiseless();
  return config;
}

TEST(RangeCamera, ThreeWallsPointCountScalesWithDensitySquared) {
  const RayCaster caster(MakeThreeWalls(ThreeWallsConfig{}));
  const Pose3 pose = CameraPose(ThreeWallsPath(ThreeWallsConfig{}, 1).front());
  for (const std::uint32_t k : {1u, 2u}) {
    RangeCameraConfig config = NoiselessSr3000();
    config.density = k;
    const PointCloud cloud = SimulateRangeCamera(caster, config, pose, 1);
    EXPECT_EQ(cloud.width, 176u * k);
    EXPECT_EQ(cloud.height, 144u * k);
    EXPECT_EQ(cloud.size(), 25344u * k * k);
    EXPECT_EQ(cloud.CountValid(), 25344u * k * k);  // every ray sees a wall
    ASSERT_TRUE(cloud.intrinsics.has_value());
    EXPECT_EQ(cloud.intrinsics->width, cloud.width);
    EXPECT_NO_THROW(cloud.CheckConsistent());
  }
  // Same field of view, a coarse sensor: K = 1..7 gives K² times the points, all valid.
  RangeCameraConfig coarse = NoiselessSr3000();
  coarse.width = 11;
  coarse.height = 9;
  for (std::uint32_t k = 1; k <= 7; ++k) {
    coarse.density = k;
    EXPECT_EQ(SimulateRangeCamera(caster, coarse, pose, 1).CountValid(), 99u * k * k) << k;
  }
}

TEST(RangeCamera, GroundTruthAndBackProjectionAreConsistent) {
  const RayCaster caster(MakeRoom(RoomConfig{}));
  const Pose3 T_world_camera = CameraPose(RoomPath(RoomConfig{}, 1).front());
  const PointCloud cloud = SimulateRangeCamera(caster, Sr3000Camera(), T_world_camera, 3);
  const CameraIntrinsics& k = *cloud.intrinsics;
  std::size_t checked = 0, labelled = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      if (!cloud.IsValid(i)) {
        EXPECT_EQ(Truth(cloud, "object_id", i), 0u);
        continue;
      }
      // Noise, mixed pixels and outliers all stay on the pixel's ray.
      const auto pixel = k.Project(cloud.points[i].cast<double>());
      ASSERT_TRUE(pixel.has_value());
      EXPECT_NEAR(pixel->x(), u, 1e-3);
      EXPECT_NEAR(pixel->y(), v, 1e-3);
      ++checked;
      const std::uint32_t object = Truth(cloud, "object_id", i);
      if (object == 0) continue;
      ++labelled;
      // The labelled point lies on the surface the ray hits (within 5 σ of the range noise).
      const V3 world = T_world_camera * cloud.points[i].cast<double>();
      const Hit hit = caster.Cast(T_world_camera.translation, world - T_world_camera.translation);
      ASSERT_TRUE(hit.hit);
      EXPECT_EQ(hit.labels.object_id, object);
      EXPECT_EQ(hit.labels.plane_id, Truth(cloud, "plane_id", i));
      EXPECT_EQ(static_cast<std::uint32_t>(hit.labels.surface_class), Truth(cloud, "class", i));
      EXPECT_NEAR((hit.point - world).norm(), 0.0, 5 * NoiseSigma(Sr3000Camera().noise, hit.range_m));
    }
  }
  EXPECT_GT(labelled, 0.9 * static_cast<double>(checked));
  // Looking at the door wall from x = 1: the centre of the image is the open door (nothing).
  EXPECT_FALSE(cloud.IsValid(cloud.Index(88, 72)));
}

// true_normals: the hit surface's normal in the sensor frame, facing the sensor, on every point
// with ground truth; NaN on the others; no normals at all without the option.
TEST(RangeCamera, TrueNormalsAreTheHitSurfacesNormals) {
  const RayCaster caster(MakeRoom(RoomConfig{}));
  const Pose3 T_world_camera = CameraPose(RoomPath(RoomConfig{}, 1).front());
  EXPECT_FALSE(SimulateRangeCamera(caster, Sr3000Camera(), T_world_camera, 3).HasNormals());
  RangeCameraConfig config = Sr3000Camera();
  config.true_normals = true;
  const PointCloud cloud = SimulateRangeCamera(caster, config, T_world_camera, 3);
  ASSERT_EQ(cloud.normals.size(), cloud.size());
  const Eigen::Matrix3d R = T_world_camera.rotation.toRotationMatrix();
  std::size_t with = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const bool truth = cloud.IsValid(i) && Truth(cloud, "object_id", i) != 0;
    ASSERT_EQ(cloud.normals[i].allFinite(), truth) << i;
    if (!truth) continue;
    ++with;
    const V3 n = cloud.normals[i].cast<double>();
    EXPECT_NEAR(n.norm(), 1.0, 1e-5);
    EXPECT_LT(n.dot(cloud.points[i].cast<double>()), 0.0);  // faces the sensor at the origin
    const V3 world = T_world_camera * cloud.points[i].cast<double>();
    const Hit hit = caster.Cast(T_world_camera.translation, world - T_world_camera.translation);
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR((R * n - hit.normal).norm(), 0.0, 1e-5);
  }
  EXPECT_GT(with, cloud.size() / 2);
}

TEST(RangeCamera, SameSeedSameBytesOtherSeedOtherNoise) {
  const RayCaster caster(MakeRoom(RoomConfig{}));
  const Pose3 pose = CameraPose(RoomPath(RoomConfig{}, 1).front());
  const PointCloud a = SimulateRangeCamera(caster, Sr3000Camera(), pose, 42);
  const PointCloud b = SimulateRangeCamera(caster, Sr3000Camera(), pose, 42);
  const PointCloud c = SimulateRangeCamera(caster, Sr3000Camera(), pose, 43);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.size() * sizeof(Eigen::Vector3f)), 0);
  EXPECT_EQ(a.intensity, b.intensity);
  for (std::size_t f = 0; f < a.extra.size(); ++f) EXPECT_EQ(a.extra[f].values, b.extra[f].values);
  EXPECT_NE(std::memcmp(a.points.data(), c.points.data(), a.size() * sizeof(Eigen::Vector3f)), 0);
  EXPECT_NE(FrameSeed(42, 0), FrameSeed(42, 1));
  EXPECT_NE(FrameSeed(42, 0), FrameSeed(43, 0));
}

// A wall facing the sensor at distance d along the optical axis.
Scene WallAt(double d) {
  Scene scene;
  scene.polygons.push_back(
      MakeRectangle(V3(d, -50, -50), V3(0, 100, 0), V3(0, 0, 100), Labels{1, 1, SurfaceClass::kSurface}));
  return scene;
}

TEST(RangeCamera, RangeNoiseSigmaMatchesTheModelAtSeveralRanges) {
  RangeCameraConfig config = Sr3000Camera();
  config.noise.outlier_fraction = 0;
  config.noise.mixed_pixel_probability = 0;
  const Pose3 pose = CameraPose(Pose3());
  for (const double d : {1.0, 3.0, 6.0}) {
    const RayCaster caster(WallAt(d));
    const PointCloud cloud = SimulateRangeCamera(caster, config, pose, 5);
    double sum2 = 0.0, sum_sigma2 = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      ASSERT_TRUE(cloud.IsValid(i));
      const V3 p = cloud.points[i].cast<double>();
      const double ideal = d * p.norm() / p.z();  // range of the wall along this ray
      sum2 += std::pow(p.norm() - ideal, 2);
      sum_sigma2 += std::pow(NoiseSigma(config.noise, ideal), 2);
      ++n;
    }
    const double measured = std::sqrt(sum2 / static_cast<double>(n)),
                 expected = std::sqrt(sum_sigma2 / static_cast<double>(n));
    EXPECT_NEAR(measured / expected, 1.0, 0.1) << "d = " << d;
    EXPECT_NEAR(expected, NoiseSigma(config.noise, d), 0.1 * NoiseSigma(config.noise, d));
  }
  EXPECT_NEAR(NoiseSigma(NoiseConfig{}, 1.0), 0.0037, 1e-12);
  EXPECT_NEAR(NoiseSigma(NoiseConfig{}, 60.0), 0.0125, 1e-12);
}

TEST(RangeCamera, KinectDepthNoiseFollowsTheAxialModel) {
  RangeCameraConfig config = KinectCamera();
  config.noise.outlier_fraction = 0;
  config.noise.mixed_pixel_probability = 0;
  config.width = 160;  // a quarter of the pixels keeps the test fast; σ is per pixel anyway
  config.height = 120;
  for (const double d : {1.0, 2.5, 4.0}) {
    const RayCaster caster(WallAt(d));
    const PointCloud cloud = SimulateRangeCamera(caster, config, CameraPose(Pose3()), 9);
    double sum2 = 0.0;
    for (const auto& p : cloud.points) sum2 += std::pow(p.z() - d, 2);
    const double sigma = std::sqrt(sum2 / static_cast<double>(cloud.size()));
    const double model = 0.0012 + 0.0019 * (d - 0.4) * (d - 0.4);
    EXPECT_NEAR(sigma / model, 1.0, 0.1) << "d = " << d;
  }
  // Depth limits apply to z: a wall at 9 m is beyond the 8 m of the Kinect preset.
  const RayCaster far(WallAt(9.0));
  EXPECT_EQ(SimulateRangeCamera(far, config, CameraPose(Pose3()), 1).CountValid(), 0u);
}

TEST(RangeCamera, AmplitudeFallsWithSquaredRange) {
  RangeCameraConfig config = NoiselessSr3000();
  config.width = 17;  // odd: the centre pixel looks straight along the axis
  config.height = 13;
  auto centre_amplitude = [&config](double d) {
    const PointCloud cloud = SimulateRangeCamera(RayCaster(WallAt(d)), config, CameraPose(Pose3()), 1);
    return cloud.intensity[cloud.Index(8, 6)];
  };
  const double a1 = centre_amplitude(1.0), a2 = centre_amplitude(2.0);
  EXPECT_NEAR(a1, config.noise.amplitude_at_1m, 0.01 * config.noise.amplitude_at_1m);
  EXPECT_NEAR(a1 / a2, 4.0, 0.05);
  RangeCameraConfig kinect = KinectCamera();
  kinect.width = 16;
  kinect.height = 12;
  EXPECT_TRUE(SimulateRangeCamera(RayCaster(WallAt(2.0)), kinect, CameraPose(Pose3()), 1).intensity.empty());
}

TEST(RangeCamera, MixedPixelsAppearOnlyAtDepthEdges) {
  Scene scene = WallAt(4.0);
  scene.boxes.push_back(
      MakeAlignedBox(V3(2, -0.5, -0.5), V3(2.5, 0.5, 0.5), Labels{2, 2, SurfaceClass::kSurface}));
  const RayCaster caster(scene);
  RangeCameraConfig config = NoiselessSr3000();
  config.noise.mixed_pixel_probability = 1.0;
  const PointCloud cloud = SimulateRangeCamera(caster, config, CameraPose(Pose3()), 1);
  std::size_t mixed = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_TRUE(cloud.IsValid(i));
    if (Truth(cloud, "object_id", i) != 0) continue;
    ++mixed;
    const double z = cloud.points[i].z();
    EXPECT_GT(z, 2.0 - 1e-6);  // between the box front and the wall
    EXPECT_LT(z, 4.01);        // the neighbour's range put on this pixel's ray
  }
  // fx = 200 px: the 1 m box front at 2 m is a 100 × 100 px square; its outline mixes on both sides.
  EXPECT_GT(mixed, 700u);
  EXPECT_LT(mixed, 900u);
  config.noise.mixed_pixel_probability = 0.0;
  const PointCloud clean = SimulateRangeCamera(caster, config, CameraPose(Pose3()), 1);
  for (std::size_t i = 0; i < clean.size(); ++i) EXPECT_NE(Truth(clean, "object_id", i), 0u);
}

TEST(RangeCamera, OutlierFractionIsHonoured) {
  RangeCameraConfig config = NoiselessSr3000();
  config.noise.outlier_fraction = 0.1;
  const PointCloud cloud = SimulateRangeCamera(RayCaster(WallAt(3.0)), config, CameraPose(Pose3()), 11);
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) outliers += Truth(cloud, "object_id", i) == 0 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(outliers) / static_cast<double>(cloud.size()), 0.1, 0.01);
}

TEST(RangeCamera, ValidateNamesTheField) {
  RangeCameraConfig config;
  config.density = 0;
  try {
    Validate(config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("density"), std::string::npos);
  }
  config = RangeCameraConfig{};
  config.noise.outlier_fraction = 2;
  EXPECT_THROW(Validate(config), std::invalid_argument);
  config = RangeCameraConfig{};
  config.max_range_m = 0.1;
  EXPECT_THROW(Validate(config), std::invalid_argument);
}

}  // namespace
}  // namespace facet::sensor
