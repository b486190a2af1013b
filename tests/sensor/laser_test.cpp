#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "facet/sensor/odometry.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::sensor {
namespace {

using V3 = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Ideal range of a horizontal beam with bearing b from the origin in three-walls (back wall at
// x = 4, side walls at y = ±1.5).
double ThreeWallsRange(double b) {
  const double back = 4.0 / std::cos(b);
  const double side = 1.5 / std::abs(std::sin(b));
  return std::abs(4.0 * std::tan(b)) <= 1.5 ? back : side;
}

TEST(Laser2D, BeamGeometryFollowsTheCarmenConvention) {
  const RayCaster caster(MakeThreeWalls(ThreeWallsConfig{}));
  Laser2DConfig config;
  config.noise = Noiseless();
  for (const std::uint32_t beams : {181u, 361u}) {
    config.beams = beams;
    const Laser2DFrame frame = SimulateLaser2D(caster, config, Pose3(), 1);
    ASSERT_EQ(frame.scan.size(), beams);
    EXPECT_DOUBLE_EQ(frame.scan.angle_min_rad, -kPi / 2);
    EXPECT_NEAR(frame.scan.angle_increment_rad, kPi / (beams - 1), 1e-15);
    EXPECT_EQ(frame.scan.max_range_m, 30.0);
    EXPECT_EQ(frame.cloud.width, beams);
    EXPECT_EQ(frame.cloud.height, 1u);
    for (std::size_t i = 0; i < beams; ++i) {
      const double b = frame.scan.BeamAngle(i);
      ASSERT_TRUE(frame.scan.IsReturn(i)) << i;
      EXPECT_NEAR(frame.scan.ranges_m[i], ThreeWallsRange(b), 1e-5) << i;
      const Eigen::Vector3f& p = frame.cloud.points[i];
      EXPECT_NEAR(std::atan2(p.y(), p.x()), b, 1e-6) << i;
      EXPECT_NEAR(p.z(), 0.0f, 1e-6f);
    }
    EXPECT_NEAR(frame.scan.ranges_m[(beams - 1) / 2], 4.0, 1e-6);  // straight ahead
  }
}

TEST(Laser2D, NoReturnReadsMaxRangeAndPoseIsPlanar) {
  RoomConfig room;
  const RayCaster caster(MakeRoom(room));
  Laser2DConfig config;
  config.noise = Noiseless();
  // Facing the open door from inside: the middle beams leave the room.
  const Pose3 pose(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, V3::UnitZ())),
                   V3(4.5, room.door_center_y_m, 1.0));
  const Laser2DFrame frame =
      SimulateLaser2D(caster, config, Pose3(Eigen::Quaterniond::Identity(), pose.translation), 1);
  EXPECT_FALSE(frame.scan.IsReturn(90));
  EXPECT_EQ(frame.scan.ranges_m[90], 30.0f);
  EXPECT_FALSE(frame.cloud.IsValid(90));
  EXPECT_EQ(frame.cloud.FindExtra("object_id")->values[90], 0.0);
  EXPECT_TRUE(frame.scan.IsReturn(0));
  EXPECT_EQ(frame.cloud.FindExtra("plane_id")->values[0], 5.0);  // wall y = 0 to the right
  const Laser2DFrame turned = SimulateLaser2D(caster, config, pose, 1);
  EXPECT_NEAR(turned.scan.robot_pose.x, 4.5, 1e-12);
  EXPECT_NEAR(turned.scan.robot_pose.theta, 0.3, 1e-12);
}

TEST(Laser2D, RangeNoiseMatchesTheLinearModel) {
  Laser2DConfig config;
  config.noise.outlier_fraction = 0;
  config.noise.mixed_pixel_probability = 0;
  config.density = 8;  // 1441 beams
  config.fov_deg = 60;
  for (const double d : {2.0, 10.0, 25.0}) {
    Scene scene;
    scene.polygons.push_back(
        MakeRectangle(V3(d, -50, -5), V3(0, 100, 0), V3(0, 0, 10), Labels{1, 1, SurfaceClass::kSurface}));
    const Laser2DFrame frame = SimulateLaser2D(RayCaster(scene), config, Pose3(), 17);
    double sum2 = 0.0, sigma2 = 0.0;
    for (std::size_t i = 0; i < frame.scan.size(); ++i) {
      const double ideal = d / std::cos(frame.scan.BeamAngle(i));
      sum2 += std::pow(frame.scan.ranges_m[i] - ideal, 2);
      sigma2 += std::pow(NoiseSigma(config.noise, ideal), 2);
    }
    EXPECT_NEAR(std::sqrt(sum2 / sigma2), 1.0, 0.1) << "d = " << d;
  }
}

TEST(Laser3D, OrganizedTiltedScanLines) {
  const RayCaster caster(MakeThreeWalls(ThreeWallsConfig{}));
  Laser3DConfig config;
  config.scan.noise = Noiseless();
  const PointCloud cloud = SimulateLaser3D(caster, config, Pose3(), 1);
  EXPECT_EQ(cloud.width, 181u);
  EXPECT_EQ(cloud.height, 91u);
  ASSERT_TRUE(cloud.HasRing());
  EXPECT_NO_THROW(cloud.CheckConsistent());
  EXPECT_FALSE(cloud.intrinsics.has_value());
  for (std::uint32_t v = 0; v < cloud.height; ++v) {
    EXPECT_EQ(cloud.ring[cloud.Index(0, v)], v);
    const double tilt = TiltRad(config, v);
    const Eigen::Vector3f& p = cloud.At(90, v);  // the forward beam of each tilted line
    if (std::abs(4.0 * std::tan(tilt)) < 2.0) {  // walls reach z = ±2
      ASSERT_TRUE(cloud.IsValid(cloud.Index(90, v))) << v;
      EXPECT_NEAR(p.x(), 4.0f, 1e-5f);
      EXPECT_NEAR(p.z(), 4.0 * std::tan(tilt), 1e-5);
    } else {
      EXPECT_FALSE(cloud.IsValid(cloud.Index(90, v))) << v;
    }
  }
  EXPECT_NEAR(TiltRad(config, 0), -kPi / 4, 1e-12);
  EXPECT_NEAR(TiltRad(config, 90), kPi / 4, 1e-12);
  config.scan.density = 2;
  EXPECT_EQ(SimulateLaser3D(caster, config, Pose3(), 1).size(), 361u * 181u);
}

TEST(LaserConfigs, ValidateNamesTheField) {
  Laser2DConfig config;
  config.beams = 1;
  try {
    Validate(config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Laser2DConfig.beams"), std::string::npos);
  }
  Laser3DConfig tilted;
  tilted.tilt_min_deg = 50;
  EXPECT_THROW(Validate(tilted), std::invalid_argument);
}

}  // namespace
}  // namespace facet::sensor

namespace facet::sensor {
namespace {

TEST(Odometry, StartsAtTruthAndDriftsWithDistance) {
  const auto body = CorridorPath(CorridorConfig{}, 200);
  std::vector<Pose2> truth;
  std::vector<double> times;
  for (std::size_t i = 0; i < body.size(); ++i) {
    truth.push_back(PlanarPose(body[i]));
    times.push_back(0.1 * static_cast<double>(i));
  }
  const auto odom = SimulateOdometry(truth, times, OdometryNoiseConfig{}, 3);
  ASSERT_EQ(odom.size(), truth.size());
  EXPECT_EQ(odom.front().pose.x, truth.front().x);
  const double final_error =
      std::hypot(odom.back().pose.x - truth.back().x, odom.back().pose.y - truth.back().y);
  EXPECT_GT(final_error, 1e-3);  // drifted ...
  EXPECT_LT(final_error, 3.0);   // ... but stays plausible over 26 m
  EXPECT_NEAR(odom[5].velocity_mps, (26.0 / 199) / 0.1, 0.3);
  // Without noise the odometry is the truth; same seed, same readings.
  const auto exact = SimulateOdometry(truth, times, OdometryNoiseConfig{0, 0, 0}, 3);
  EXPECT_NEAR(exact.back().pose.x, truth.back().x, 1e-9);
  EXPECT_NEAR(exact.back().pose.y, truth.back().y, 1e-9);
  EXPECT_EQ(SimulateOdometry(truth, times, OdometryNoiseConfig{}, 3).back().pose.x, odom.back().pose.x);
  EXPECT_THROW(SimulateOdometry(truth, {}, OdometryNoiseConfig{}, 3), std::invalid_argument);
  EXPECT_THROW(SimulateOdometry(truth, times, OdometryNoiseConfig{-1, 0, 0}, 3), std::invalid_argument);
}

/// σ over `seeds` runs of the end pose's x, y and θ error of odometry along `truth`.
Eigen::Vector3d EndErrorSigma(const std::vector<Pose2>& truth, const OdometryNoiseConfig& config, int seeds) {
  const std::vector<double> times(truth.size(), 0.0);
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (int seed = 1; seed <= seeds; ++seed) {
    const Pose2 end = SimulateOdometry(truth, times, config, std::uint64_t(seed)).back().pose;
    const Eigen::Vector3d e(end.x - truth.back().x, end.y - truth.back().y,
                            std::remainder(end.theta - truth.back().theta, 2.0 * kPi));
    sum_sq += e.cwiseProduct(e);
  }
  return (sum_sq / double(seeds)).cwiseSqrt();
}

/// Poses every `step` along a straight `length` metres (x axis) or, with `turn`, turning on the spot.
std::vector<Pose2> Steps(double length, double step, bool turn) {
  std::vector<Pose2> poses;
  const int n = int(std::lround(length / step));
  for (int i = 0; i <= n; ++i) poses.push_back(turn ? Pose2(0.0, 0.0, i * step) : Pose2(i * step, 0.0, 0.0));
  return poses;
}

// The noise is a random walk in distance and turn: a step's variance ∝ its length, so the error
// accumulated over a path is the same whether the path is cut into 0.1 m or 1 m steps (with
// σ ∝ step length, the earlier model, 0.1 m steps gave √10 times less error over the same path).
TEST(Odometry, AccumulatedErrorDoesNotDependOnTheStepLength) {
  const OdometryNoiseConfig c;
  const OdometryStepSigma metre = StepSigma(c, Pose2(1.0, 0.0, 0.0)), radian = StepSigma(c, Pose2(0.0, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(metre.translation_m, 0.02);  // a 1 m step keeps the earlier model's σ
  EXPECT_DOUBLE_EQ(metre.rotation_rad, 0.01);
  EXPECT_DOUBLE_EQ(radian.translation_m, 0.0);
  EXPECT_DOUBLE_EQ(radian.rotation_rad, 0.02);
  EXPECT_NEAR(StepSigma(c, Pose2(0.1, 0.0, 0.0)).translation_m, 0.02 * std::sqrt(0.1), 1e-12);
  EXPECT_DOUBLE_EQ(StepSigma(Scaled(c, 3.0), Pose2(1.0, 0.0, 1.0)).rotation_rad,
                   3.0 * StepSigma(c, Pose2(1.0, 0.0, 1.0)).rotation_rad);
  // Translation only, 10 m straight: σ of x = 0.02 √10 m whatever the step (1000 runs: ±5 % is
  // > 2 standard errors of a σ estimate).
  const OdometryNoiseConfig translation{0.02, 0.0, 0.0};
  const double expected_m = 0.02 * std::sqrt(10.0);
  for (double step : {0.1, 1.0}) {
    SCOPED_TRACE(step);
    const Eigen::Vector3d sigma = EndErrorSigma(Steps(10.0, step, false), translation, 1000);
    EXPECT_NEAR(sigma.x(), expected_m, 0.05 * expected_m);
    EXPECT_NEAR(sigma.z(), 0.0, 1e-12);
  }
  // Rotation: 10 m straight gives σ_θ = 0.01 √10 rad, 6 rad on the spot 0.02 √6 rad, whatever the step.
  const OdometryNoiseConfig rotation{0.0, 0.01, 0.02};
  for (double step : {0.1, 1.0}) {
    SCOPED_TRACE(step);
    EXPECT_NEAR(EndErrorSigma(Steps(10.0, step, false), rotation, 1000).z(), 0.01 * std::sqrt(10.0),
                0.05 * 0.01 * std::sqrt(10.0));
    EXPECT_NEAR(EndErrorSigma(Steps(6.0, step, true), rotation, 1000).z(), 0.02 * std::sqrt(6.0),
                0.05 * 0.02 * std::sqrt(6.0));
  }
  EXPECT_THROW(Validate(OdometryNoiseConfig{0.0, std::nan(""), 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace facet::sensor
