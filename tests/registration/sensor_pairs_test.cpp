// Regression pairs from `facet simulate --scene room --frames 4 --seed 1`: frame 1 registered to
// frame 0 (10 cm forward, 4.6° yaw) and back, for the SR-3000, the CamCube and a Kinect (at half
// resolution to keep the test fast), from perturbed starts up to 30° / 0.5 m. Before the limit
// shrank gradually, SR-3000 1→0 ended 29 cm off with status "converged" and every Kinect pair
// ended in max_iterations near the identity. The rule asserted everywhere: a pose reported as
// converged is right; a pair whose geometry leaves the sideways motion almost free says so.
#include <gtest/gtest.h>

#include <random>

#include "facet/registration/icp.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::registration {
namespace {

struct SensorPair {
  PointCloud frame0, frame1;
  Pose3 T_0_1;  ///< truth: frame 1 into frame 0
};

SensorPair RoomFrames(const sensor::RangeCameraConfig& camera) {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const auto path = sensor::RoomPath(room, 4);
  const Pose3 T_world_0 = sensor::CameraPose(path[0]), T_world_1 = sensor::CameraPose(path[1]);
  SensorPair p;
  p.frame0 = sensor::SimulateRangeCamera(caster, camera, T_world_0, sensor::FrameSeed(1, 0));
  p.frame1 = sensor::SimulateRangeCamera(caster, camera, T_world_1, sensor::FrameSeed(1, 1));
  p.T_0_1 = T_world_0.Inverse() * T_world_1;
  return p;
}

Pose3 PerturbationDeg(double angle_deg, double shift_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis)), shift_m * dir);
}

// Forward (1 → 0) and inverse (0 → 1) from the identity and from the truth perturbed by each of
// `starts` (degrees, metres). Starts up to `sure_deg` must converge within max_m / max_deg; beyond,
// a result may fail (max_iterations, no_overlap) but must never be "converged" and wrong. With
// `degenerate_ok`, "degenerate" is accepted instead of convergence.
void RunStarts(const SensorPair& p, const std::vector<std::pair<double, double>>& starts, double sure_deg,
               double max_m, double max_deg, bool degenerate_ok = false, const IcpConfig& config = {}) {
  for (const bool inverse : {false, true}) {
    const PointCloud& source = inverse ? p.frame0 : p.frame1;
    const PointCloud& target = inverse ? p.frame1 : p.frame0;
    const Pose3 truth = inverse ? p.T_0_1.Inverse() : p.T_0_1;
    for (std::size_t k = 0; k <= starts.size(); ++k) {
      const double angle = k == 0 ? 0.0 : starts[k - 1].first, shift = k == 0 ? 0.0 : starts[k - 1].second;
      SCOPED_TRACE(std::string(inverse ? "inverse" : "forward") + (k == 0 ? " from the identity" : " from the truth +" + std::to_string(angle) + " deg " + std::to_string(shift) + " m"));
      const Pose3 init = k == 0 ? Pose3() : PerturbationDeg(angle, shift, 200 + k) * truth;
      const IcpResult r = AlignIcp(source, target, init, config);
      const double err_m = TranslationDistanceBetween(r.T_target_source, truth);
      const double err_deg = RotationAngleBetween(r.T_target_source, truth) * 180.0 / M_PI;
      if (r.converged) {
        EXPECT_LT(err_m, max_m) << "converged but wrong (" << err_deg << " deg) overlap " << r.overlap << " cond " << r.conditioning << " rmse " << r.rmse_m << " it " << r.iterations << " limit " << r.final_limit_m;
        EXPECT_LT(err_deg, max_deg) << "converged but wrong (" << err_m << " m)";
      } else if (degenerate_ok && r.status == IcpStatus::kDegenerate) {
        EXPECT_FALSE(r.reason.empty());
      } else if (angle <= sure_deg) {
        ADD_FAILURE() << ToString(r.status) << ": " << r.reason << " (error " << err_m << " m, " << err_deg << " deg)";
      }
    }
  }
}

TEST(IcpSensorPairs, Sr3000Room) {
  RunStarts(RoomFrames(sensor::Sr3000Camera()), {{10, 0.2}, {20, 0.3}, {30, 0.5}}, 20.0, 0.01, 0.2);
}

TEST(IcpSensorPairs, CamCubeRoomIsRightOrSaysDegenerate) {
  // The CamCube's narrower view sees the room's far wall, floor and ceiling but hardly the box
  // and table faces that fix the sideways motion (conditioning ≈ 0.004 where it slid 29 cm).
  RunStarts(RoomFrames(sensor::CamCube2Camera()), {}, 0.0, 0.01, 0.2, true);
}

TEST(IcpSensorPairs, CamCubeRoomOnTheVoxelPlanesIsNeverConvergedAndWrong) {
  // `--search voxel-planes` (5000 source points). Forward, it slid 30.1 cm along the far wall and
  // said converged: the conditioning on its finest cells' normals was 0.0185 (the kd-tree's 20-NN
  // normals: 0.0032 at that pose). Now the conditioning takes planes of normal_neighbors' support:
  // degenerate. The inverse slides 21 cm and ends max_iterations, which is no false claim: only a
  // converged pose must be right here (sure_deg < 0 accepts every other status).
  IcpConfig config;
  config.target_search = IcpTargetSearch::kVoxelPlanes;
  config.max_match_points = 5000;
  RunStarts(RoomFrames(sensor::CamCube2Camera()), {}, -1.0, 0.01, 0.2, true, config);
}

TEST(IcpSensorPairs, AutoSearchKeepsThePlanesOnlyWhenConvergedElseTheKdTreesVerdict) {
  // IcpTargetSearch::kAuto: the voxel planes (5000 points) when they converge, else the kd-tree from
  // the start. The SR-3000 pair is held to the same bounds as the kd-tree above, from the same starts.
  IcpConfig config;
  config.target_search = IcpTargetSearch::kAuto;
  RunStarts(RoomFrames(sensor::Sr3000Camera()), {{10, 0.2}, {20, 0.3}, {30, 0.5}}, 20.0, 0.01, 0.2, false,
            config);
  const SensorPair sr = RoomFrames(sensor::Sr3000Camera());
  const IcpResult fast = AlignIcp(sr.frame1, sr.frame0, Pose3(), config);
  EXPECT_TRUE(fast.converged) << fast.reason;
  EXPECT_EQ(fast.target_search, IcpTargetSearch::kVoxelPlanes);
  EXPECT_LE(fast.source_points, config.auto_plane_points);  // every n-th of the reduced source
  // The CamCube pair: the planes slide (max_iterations, 21-23 cm) or say degenerate; the result is
  // the kd-tree's, right or degenerate, never the planes' unfinished pose.
  const SensorPair cam = RoomFrames(sensor::CamCube2Camera());
  RunStarts(cam, {}, 0.0, 0.01, 0.2, true, config);
  for (const bool inverse : {false, true}) {
    const IcpResult r =
        AlignIcp(inverse ? cam.frame0 : cam.frame1, inverse ? cam.frame1 : cam.frame0, Pose3(), config);
    IcpConfig exact = config;
    exact.target_search = IcpTargetSearch::kKdTree;
    const IcpResult k =
        AlignIcp(inverse ? cam.frame0 : cam.frame1, inverse ? cam.frame1 : cam.frame0, Pose3(), exact);
    if (r.target_search == IcpTargetSearch::kKdTree) {
      EXPECT_EQ(r.status, k.status) << (inverse ? "inverse" : "forward");
      EXPECT_EQ(r.iterations, k.iterations);
      EXPECT_LT(TranslationDistanceBetween(r.T_target_source, k.T_target_source), 1e-12);
    } else {
      EXPECT_TRUE(r.converged) << "the planes' result is kept only when converged";
    }
  }
  // Point to point has no voxel planes: kAuto is the kd-tree.
  IcpConfig horn = config;
  horn.metric = IcpMetric::kPointToPoint;
  EXPECT_EQ(AlignIcp(sr.frame1, sr.frame0, Pose3(), horn).target_search, IcpTargetSearch::kKdTree);
  IcpConfig bad = config;
  bad.auto_plane_points = 5;
  EXPECT_THROW(AlignIcp(sr.frame1, sr.frame0, Pose3(), bad), std::invalid_argument);
}

TEST(IcpSensorPairs, KinectRoomAtHalfResolution) {
  sensor::RangeCameraConfig kinect = sensor::KinectCamera();
  kinect.width /= 2;
  kinect.height /= 2;
  // The Kinect's σ grows to ≈ 5 cm at the far wall: 0.5–1.8 cm / <= 0.3° measured (docs), so this
  // sensor is held to 2.5 cm / 0.4°, not the 1 cm / 0.2° of the ToF cameras.
  RunStarts(RoomFrames(kinect), {{20, 0.3}}, 20.0, 0.025, 0.4);
}

}  // namespace
}  // namespace facet::registration
