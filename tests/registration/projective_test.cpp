// The projective target search of point-to-plane ICP (IcpTargetSearch::kProjective): the pinhole
// fit against the simulator's intrinsics, ICP on the simulated SR-3000 room pair forward and
// inverse from perturbed starts, the targets it refuses (not organized, not a pinhole image) and
// bad input (NaN pixels, no overlap, one plane).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "facet/registration/icp.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"
#include "projective.hpp"
#include "room_pair.hpp"

namespace facet::registration {
namespace {

IcpConfig Projective() {
  IcpConfig c;
  c.target_search = IcpTargetSearch::kProjective;
  return c;
}

double ProjDeg(double rad) { return rad * 180.0 / M_PI; }

/// A target the projective search refuses is aligned by the kd-tree search, and correctly.
void ExpectKdTreeFallbackAligns(const PairFixture& f, const PointCloud& refused_target) {
  const IcpResult r = AlignIcp(f.source, refused_target, Pose3(), Projective());
  EXPECT_EQ(r.target_search, IcpTargetSearch::kKdTree);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LT(TranslationDistanceBetween(r.T_target_source, f.truth), 0.02);
}

TEST(ProjectiveSearch, PinholeFitRecoversTheSimulatorsIntrinsics) {
  const PairFixture f = RoomPair();
  ASSERT_TRUE(f.target.intrinsics.has_value());
  const CameraIntrinsics& k = *f.target.intrinsics;
  // The simulator's own intrinsics reproduce its pixels: used as given.
  const CameraFit given = detail::FitTargetCamera(f.target);
  ASSERT_TRUE(given.ok()) << given.reason;
  EXPECT_EQ(given.status, CameraFitStatus::kGiven);
  EXPECT_EQ(given.intrinsics.fx, k.fx);
  EXPECT_LT(given.rms_px, 0.01);
  // Without them, the fit returns them.
  PointCloud bare = f.target;
  bare.intrinsics.reset();
  const CameraFit fit = detail::FitTargetCamera(bare);
  ASSERT_TRUE(fit.ok()) << fit.reason;
  EXPECT_EQ(fit.status, CameraFitStatus::kFitted);
  EXPECT_NEAR(fit.intrinsics.fx, k.fx, 1e-3 * k.fx);
  EXPECT_NEAR(fit.intrinsics.fy, k.fy, 1e-3 * k.fy);
  EXPECT_NEAR(fit.intrinsics.cx, k.cx, 0.05);
  EXPECT_NEAR(fit.intrinsics.cy, k.cy, 0.05);
  EXPECT_LT(fit.rms_px, 0.01);
}

TEST(ProjectiveSearch, RoomPairForwardAndInverseFromPerturbedStarts) {
  const PairFixture f = RoomPair();
  for (const bool inverse : {false, true}) {
    const PointCloud& source = inverse ? f.target : f.source;
    const PointCloud& target = inverse ? f.source : f.target;
    const Pose3 truth = inverse ? f.truth.Inverse() : f.truth;
    int k = 0;
    for (const auto& [angle_deg, shift] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0.2}, {20, 0.3}, {30, 0.5}}) {
      SCOPED_TRACE(std::string(inverse ? "inverse " : "forward ") + std::to_string(angle_deg) + " deg " +
                   std::to_string(shift) + " m");
      IcpConfig config = Projective();
      config.max_iterations = 50;
      config.max_correspondence_m = std::max(0.5, 2.0 * shift + 0.05 * angle_deg);
      const Pose3 start = Perturbation(angle_deg * M_PI / 180.0, shift, 100 + k++) * truth;
      const IcpResult r = AlignIcp(source, target, start, config);
      EXPECT_EQ(r.target_search, IcpTargetSearch::kProjective);
      EXPECT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
      const double err_m = TranslationDistanceBetween(r.T_target_source, truth);
      const double err_deg = ProjDeg(RotationAngleBetween(r.T_target_source, truth));
      std::printf("projective %s %g deg %g m: %s %.3f cm %.4f deg, %zu iterations\n", inverse ? "inverse" : "forward",
                  angle_deg, shift, ToString(r.status).c_str(), 100 * err_m, err_deg, r.iterations);
      EXPECT_LT(err_m, 0.02);
      EXPECT_LT(err_deg, 0.5);
    }
  }
}

// The simulated Kinect room at half resolution (σ ≈ 4 cm at the far wall, 2 cm pixels there), library
// defaults, the bench's 50 iterations: the near phase must not crawl. With the nearest of the 3×3
// pixels in 3D as every partner (f8f60b9) its steps shrank ×0.9 an iteration: max_iterations at 50
// (0.33 cm), converged at 56 when allowed 100; with the projected pixel where the patch is noisy,
// converged at 27 (0.42 cm; over six simulator seeds, allowed 100 iterations: 0.08–0.42 cm in 26–31
// iterations, against 0.20–0.47 cm in 42–93).
TEST(ProjectiveSearch, NoisyKinectPairConvergesWithinTheBenchsIterations) {
  sensor::RangeCameraConfig kinect = sensor::KinectCamera();
  kinect.width /= 2;
  kinect.height /= 2;
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const auto path = sensor::RoomPath(room, 12);
  const Pose3 T_world_target = sensor::CameraPose(path[3]), T_world_source = sensor::CameraPose(path[5]);
  const PointCloud target = sensor::SimulateRangeCamera(caster, kinect, T_world_target, 11);
  const PointCloud source = sensor::SimulateRangeCamera(caster, kinect, T_world_source, 12);
  const Pose3 truth = T_world_target.Inverse() * T_world_source;
  IcpConfig config = Projective();
  config.max_iterations = 50;
  const IcpResult r = AlignIcp(source, target, Pose3(), config);
  const double err_m = TranslationDistanceBetween(r.T_target_source, truth);
  const double err_deg = ProjDeg(RotationAngleBetween(r.T_target_source, truth));
  std::printf("projective kinect half resolution: %s %.3f cm %.4f deg, %zu iterations\n", ToString(r.status).c_str(),
              100 * err_m, err_deg, r.iterations);
  EXPECT_EQ(r.target_search, IcpTargetSearch::kProjective);
  ASSERT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
  // The ToF cameras' bound of IcpSensorPairs (1 cm / 0.2°), tighter than the Kinect's 2.5 cm / 0.4°
  // there (the kd-tree search, from a 20° / 0.3 m start).
  EXPECT_LT(err_m, 0.01);
  EXPECT_LT(err_deg, 0.2);
}

// Two SR-3000 frames of the room from the same pose (other noise draws), started 1 cm / 0.5° off:
// the floor, the ceiling and the side walls are seen obliquely, so their pixels lie farther apart in
// 3D than a fronto-parallel patch allows. When a patch's ball took the fronto-parallel spacing only,
// 40 % of the patches had fewer than 6 samples and no plane: 0.61 of the source matched (the
// kd-tree 0.94), and the pose dithered 0.1–0.4 mm a step to max_iterations (the last frame of
// GlobalConsistency.LoopClosuresPullADriftingWalkBack against its first).
TEST(ProjectiveSearch, ObliqueSurfacesKeepTheirPatchPlanesAndTheDitherSettles) {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const Pose3 pose = sensor::CameraPose(sensor::RoomPath(room, 8)[0]);
  const PointCloud target = sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), pose, 31);
  const PointCloud source = sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), pose, 32);
  const Pose3 start(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d::UnitY())),
                    Eigen::Vector3d(0.01, 0.0, 0.0));
  IcpConfig config = Projective();
  config.max_source_points = 4000;  // the loop-closure test's setting: a coarser voxel, wider patches
  const IcpResult r = AlignIcp(source, target, start, config);
  std::printf("projective same pose: %s %.3f mm %.4f deg, %zu iterations, overlap %.3f\n", ToString(r.status).c_str(),
              1e3 * r.T_target_source.translation.norm(), ProjDeg(RotationAngleBetween(r.T_target_source, Pose3())),
              r.iterations, r.overlap);
  EXPECT_EQ(r.target_search, IcpTargetSearch::kProjective);
  ASSERT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
  EXPECT_GT(r.overlap, 0.85);
  EXPECT_LT(r.iterations, 40u);
  EXPECT_LT(r.T_target_source.translation.norm(), 0.003);
  EXPECT_LT(ProjDeg(RotationAngleBetween(r.T_target_source, Pose3())), 0.05);
}

// Coarse to fine (IcpConfig::projective_levels, detail::SourceLevels) against every near iteration on
// all points, the SR-3000 room pair forward and inverse from the identity: both converge, and their
// poses agree within 3 standard errors of the fine level's translation (RMSE / √inliers per axis;
// the rotation's the same over the pairs' 1 m lever arm or more).
TEST(ProjectiveSearch, CoarseToFineAgreesWithFullResolutionWithinTheNoise) {
  const PairFixture f = RoomPair();
  for (const bool inverse : {false, true}) {
    SCOPED_TRACE(inverse ? "inverse" : "forward");
    const PointCloud& source = inverse ? f.target : f.source;
    const PointCloud& target = inverse ? f.source : f.target;
    const Pose3 truth = inverse ? f.truth.Inverse() : f.truth;
    IcpConfig full = Projective();
    full.projective_levels = 1;
    const IcpResult a = AlignIcp(source, target, Pose3(), full);
    const IcpResult b = AlignIcp(source, target, Pose3(), Projective());
    ASSERT_TRUE(a.converged) << a.reason;
    ASSERT_TRUE(b.converged) << b.reason;
    EXPECT_EQ(b.target_search, IcpTargetSearch::kProjective);
    // The result's numbers are the full level's: every source point matched in the last iteration.
    EXPECT_EQ(b.source_points, a.source_points);
    EXPECT_NEAR(static_cast<double>(b.inliers), static_cast<double>(a.inliers), 0.01 * static_cast<double>(a.inliers));
    const double sigma_m = a.rmse_m / std::sqrt(static_cast<double>(a.inliers));
    const double dt = TranslationDistanceBetween(a.T_target_source, b.T_target_source);
    const double dr = RotationAngleBetween(a.T_target_source, b.T_target_source);
    std::printf("projective %s: full %.4f cm %zu iterations, coarse to fine %.4f cm %zu iterations; apart %.4f mm "
                "%.5f deg, sigma %.4f mm\n",
                inverse ? "inverse" : "forward", 100 * TranslationDistanceBetween(a.T_target_source, truth), a.iterations,
                100 * TranslationDistanceBetween(b.T_target_source, truth), b.iterations, 1e3 * dt, ProjDeg(dr),
                1e3 * sigma_m);
    EXPECT_LT(dt, 3.0 * std::sqrt(3.0) * sigma_m);
    EXPECT_LT(dr, 3.0 * std::sqrt(3.0) * sigma_m / 1.0);
  }
  IcpConfig bad = Projective();
  for (const std::size_t levels : {std::size_t{0}, std::size_t{9}}) {
    bad.projective_levels = levels;
    try {
      Validate(bad);
      ADD_FAILURE() << "projective_levels = " << levels << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("projective_levels"), std::string::npos) << e.what();
    }
  }
}

TEST(ProjectiveSearch, UnorganizedTargetFallsBackToTheKdTree) {
  const PairFixture f = RoomPair();
  PointCloud flat = f.target;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  const CameraFit fit = detail::FitTargetCamera(flat);
  EXPECT_EQ(fit.status, CameraFitStatus::kNotOrganized);
  EXPECT_NE(fit.reason.find("not organized"), std::string::npos) << fit.reason;
  ExpectKdTreeFallbackAligns(f, flat);
}

TEST(ProjectiveSearch, TargetThatIsNotAPinholeImageFallsBack) {
  // The same points with the columns in a shuffled order: organized, but no central projection
  // maps them to their pixels.
  const PairFixture f = RoomPair();
  PointCloud shuffled = f.target;
  std::vector<std::uint32_t> order(shuffled.width);
  for (std::uint32_t u = 0; u < shuffled.width; ++u) order[u] = u;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
  for (std::uint32_t v = 0; v < shuffled.height; ++v)
    for (std::uint32_t u = 0; u < shuffled.width; ++u)
      shuffled.points[shuffled.Index(u, v)] = f.target.At(order[u], v);
  const CameraFit fit = detail::FitTargetCamera(shuffled);
  EXPECT_EQ(fit.status, CameraFitStatus::kResidualTooLarge);
  EXPECT_GT(fit.rms_px, detail::kMaxPinholeRmsPx);
  EXPECT_NE(fit.reason.find("px RMS"), std::string::npos) << fit.reason;
  ExpectKdTreeFallbackAligns(f, shuffled);
}

TEST(ProjectiveSearch, ViewpointThatIsNotTheCamerasFitsInTheCloudsFrame) {
  // The PCL tutorial's Kinect captures: VIEWPOINT 0 0 0 0 1 0 0 (a half turn about x) over points
  // given in the camera frame; in that "sensor frame" every pixel lies behind the camera.
  PairFixture f = RoomPair();
  f.target.sensor_pose = Pose3(Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0), Eigen::Vector3d::Zero());
  const CameraFit fit = detail::FitTargetCamera(f.target);
  ASSERT_TRUE(fit.ok()) << fit.reason;
  EXPECT_LT(fit.rms_px, 0.01);
  EXPECT_LT(fit.T_frame_camera.translation.norm() + fit.T_frame_camera.rotation.vec().norm(), 1e-12);
  const IcpResult r = AlignIcp(f.source, f.target, Pose3(), Projective());
  EXPECT_EQ(r.target_search, IcpTargetSearch::kProjective);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LT(TranslationDistanceBetween(r.T_target_source, f.truth), 0.02);
}

TEST(ProjectiveSearch, NanPixelsAreSkipped) {
  // A third of the target's pixels invalid (every third one, and a whole band of rows).
  const PairFixture f = RoomPair();
  PointCloud holes = f.target;
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < holes.size(); i += 3) holes.points[i] = nan;
  for (std::uint32_t v = holes.height / 3; v < holes.height / 3 + 10; ++v)
    for (std::uint32_t u = 0; u < holes.width; ++u) holes.points[holes.Index(u, v)] = nan;
  const IcpResult r = AlignIcp(f.source, holes, Pose3(), Projective());
  EXPECT_EQ(r.target_search, IcpTargetSearch::kProjective);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LT(TranslationDistanceBetween(r.T_target_source, f.truth), 0.02);
  EXPECT_LT(ProjDeg(RotationAngleBetween(r.T_target_source, f.truth)), 0.5);
  // Every pixel invalid: too few points, not a crash.
  PointCloud none = f.target;
  std::fill(none.points.begin(), none.points.end(), nan);
  const IcpResult empty = AlignIcp(f.source, none, Pose3(), Projective());
  EXPECT_EQ(empty.status, IcpStatus::kTooFewPoints);
  EXPECT_FALSE(empty.converged);
}

TEST(ProjectiveSearch, NonCentralTargetUsesARayTable) {
  // An SR4000-like target: no central projection with radial terms maps its points to their
  // pixels (the real frames: 1.3-1.5 px RMS). Each row of the simulated SR-3000 target is shifted
  // sideways by round(2 sin(2 pi v / 36)) pixels (a smooth per-row calibration offset): the radial
  // fit is refused, the per-pixel ray table makes the projection exact again.
  const PairFixture f = RoomPair();
  PointCloud warped = f.target;
  warped.intrinsics.reset();
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (std::uint32_t v = 0; v < warped.height; ++v) {
    const int shift = static_cast<int>(std::lround(2.0 * std::sin(2.0 * M_PI * v / 36.0)));
    for (std::uint32_t u = 0; u < warped.width; ++u) {
      const int from = static_cast<int>(u) + shift;
      warped.points[warped.Index(u, v)] =
          from >= 0 && from < static_cast<int>(warped.width) ? f.target.At(static_cast<std::uint32_t>(from), v) : nan;
    }
  }
  const CameraFit fit = detail::FitTargetCamera(warped);
  EXPECT_EQ(fit.status, CameraFitStatus::kResidualTooLarge);
  EXPECT_GT(fit.rms_px, detail::kMaxPinholeRmsPx);
  const detail::RayTable table = detail::BuildRayTable(warped, fit);
  ASSERT_TRUE(table.ok) << table.reason;
  EXPECT_LE(table.p90_px, detail::kMaxPinholeRmsPx);
  EXPECT_EQ(table.offset.size(), warped.size());
  // ICP onto the warped target, and from it (the source organized normally), both on the image.
  for (const bool inverse : {false, true}) {
    SCOPED_TRACE(inverse ? "inverse" : "forward");
    const PointCloud& source = inverse ? warped : f.source;
    const PointCloud& target = inverse ? f.source : warped;
    const Pose3 truth = inverse ? f.truth.Inverse() : f.truth;
    const IcpResult r = AlignIcp(source, target, Pose3(), Projective());
    EXPECT_EQ(r.target_search, IcpTargetSearch::kProjective);
    EXPECT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
    const double err_m = TranslationDistanceBetween(r.T_target_source, truth);
    const double err_deg = ProjDeg(RotationAngleBetween(r.T_target_source, truth));
    std::printf("ray table %s: %s %.3f cm %.4f deg, %zu iterations (fit %.2f px RMS, table p90 %.3f px, %zu replaced)\n",
                inverse ? "inverse" : "forward", ToString(r.status).c_str(), 100 * err_m, err_deg, r.iterations, fit.rms_px,
                table.p90_px, table.replaced);
    EXPECT_LT(err_m, 0.005);
    EXPECT_LT(err_deg, 0.1);
  }
  // The columns shuffled: no smooth table either, the kd-tree aligns instead (TargetThatIsNotAPinholeImageFallsBack).
  PointCloud shuffled = warped;
  std::vector<std::uint32_t> order(shuffled.width);
  for (std::uint32_t u = 0; u < shuffled.width; ++u) order[u] = u;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
  for (std::uint32_t v = 0; v < shuffled.height; ++v)
    for (std::uint32_t u = 0; u < shuffled.width; ++u) shuffled.points[shuffled.Index(u, v)] = warped.At(order[u], v);
  const detail::RayTable refused = detail::BuildRayTable(shuffled, detail::FitTargetCamera(shuffled));
  EXPECT_FALSE(refused.ok);
  EXPECT_TRUE(refused.offset.empty());
  EXPECT_NE(refused.reason.find("ray table"), std::string::npos) << refused.reason;
  // No table for an unorganized target, nor without a model to correct.
  PointCloud flat = warped;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  EXPECT_FALSE(detail::BuildRayTable(flat, fit).ok);
  PointCloud none = warped;
  std::fill(none.points.begin(), none.points.end(), nan);
  const CameraFit no_model = detail::FitTargetCamera(none);
  EXPECT_EQ(no_model.status, CameraFitStatus::kTooFewSamples);
  const detail::RayTable empty = detail::BuildRayTable(none, no_model);
  EXPECT_FALSE(empty.ok);
  EXPECT_FALSE(empty.reason.empty());
}

TEST(ProjectiveSearch, NoOverlapAndOnePlaneAreReported) {
  const PairFixture f = RoomPair();
  // The source 20 m behind the camera: nothing projects into the image.
  const IcpResult away = AlignIcp(f.source, f.target, Pose3(Eigen::Quaterniond::Identity(), {0, 0, -20}), Projective());
  EXPECT_EQ(away.target_search, IcpTargetSearch::kProjective);
  EXPECT_EQ(away.status, IcpStatus::kNoOverlap) << away.reason;
  EXPECT_FALSE(away.reason.empty());
  // A camera facing one wall: an organized image of a single plane, the sideways motion free.
  const int n = 60;
  PointCloud wall = PointCloud::Organized(n, n);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u)
      wall.points[wall.Index(u, v)] = Eigen::Vector3f(0.02f * static_cast<float>(u - 30), 0.02f * static_cast<float>(v - 30), 2.0f);
  const IcpResult flat = AlignIcp(wall, wall, Pose3(Eigen::Quaterniond::Identity(), {0.05, 0.02, 0.01}), Projective());
  EXPECT_EQ(flat.target_search, IcpTargetSearch::kProjective);
  EXPECT_EQ(flat.status, IcpStatus::kDegenerate) << flat.reason;
}

}  // namespace
}  // namespace facet::registration
