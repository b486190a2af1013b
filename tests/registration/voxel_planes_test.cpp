// The voxel-plane target search of point-to-plane ICP (IcpTargetSearch::kVoxelPlanes): its hash
// index against std::unordered_map, the cells' planes against the surfaces they were built from,
// ICP on the simulated SR-3000 room pair forward and inverse from perturbed starts, bad input.
#include <gtest/gtest.h>

#include <random>
#include <unordered_map>

#include "facet/registration/icp.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "sheet_cloud.hpp"
#include "voxel_planes.hpp"

namespace facet::registration {
namespace {

TEST(VoxelPlanes, CellIndexAgreesWithAMap) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> coord(-3000, 3000);
  detail::CellIndex index(4);  // grows many times
  std::unordered_map<std::uint64_t, std::uint32_t> oracle;
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t key = detail::PackCell({coord(rng), coord(rng), coord(rng) / 100});
    const std::uint32_t slot = index.Insert(key);
    const auto [it, inserted] = oracle.try_emplace(key, static_cast<std::uint32_t>(oracle.size()));
    ASSERT_EQ(slot, it->second) << "insert " << i;
  }
  EXPECT_EQ(index.size(), oracle.size());
  for (const auto& [key, slot] : oracle) ASSERT_EQ(index.Find(key), slot);
  EXPECT_EQ(index.Find(detail::PackCell({5000, 5000, 5000})), detail::CellIndex::kNone);
  // Cells are floor(p / h): negative coordinates too.
  EXPECT_EQ(detail::CellOf({-0.01, 0.0, 0.29}, 10.0), Eigen::Vector3i(-1, 0, 2));
}

TEST(VoxelPlanes, CellsHoldThePlaneOfTheirPoints) {
  std::vector<Eigen::Vector3d> points;  // a floor z = 0 and a wall x = 1, 2 cm apart
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) {
      points.emplace_back(i * 0.02, j * 0.02, 0.0);
      points.emplace_back(1.0, j * 0.02, 0.1 + i * 0.02);
    }
  const detail::VoxelPlanes planes(points, 0.1, 0.8, 5, Eigen::Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(planes.levels(), 4u);  // 0.1, 0.2, 0.4, 0.8 m
  EXPECT_GE(planes.finest().size(), 50u);
  const detail::PlaneMatch floor = planes.Find({0.33, 0.47, 0.004});
  ASSERT_NE(floor.plane, nullptr);
  EXPECT_DOUBLE_EQ(floor.cell_m, 0.1);
  EXPECT_GT(floor.plane->normal.z(), 0.999f) << "towards the viewpoint";
  EXPECT_NEAR(floor.plane->centroid.z(), 0.0, 1e-9);
  const detail::PlaneMatch wall = planes.Find({0.99, 0.47, 0.5});
  ASSERT_NE(wall.plane, nullptr);
  EXPECT_LT(wall.plane->normal.x(), -0.999f);
  // A point above the floor in an empty fine cell finds a coarser cell's plane; far away, none.
  const detail::PlaneMatch above = planes.Find({0.33, 0.47, 0.15});
  ASSERT_NE(above.plane, nullptr);
  EXPECT_GT(above.cell_m, 0.1);
  EXPECT_EQ(planes.Find({5.0, 5.0, 5.0}).plane, nullptr);
  // Points on a line fit no plane.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 100; ++i) line.emplace_back(i * 0.01, 0.0, 1.0);
  EXPECT_TRUE(detail::VoxelPlanes(line, 0.1, 0.8, 5, Eigen::Vector3d::Zero()).finest().empty());
}

// Frames 3 and 5 of the simulated SR-3000 room walk and their true relative pose.
struct SimulatedRoomPair {
  PointCloud a, b;
  Pose3 T_a_b;
};

SimulatedRoomPair MakeSimulatedRoomPair() {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const auto path = sensor::RoomPath(room, 12);
  const Pose3 T_world_a = sensor::CameraPose(path[3]), T_world_b = sensor::CameraPose(path[5]);
  return {sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), T_world_a, 11),
          sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), T_world_b, 12),
          T_world_a.Inverse() * T_world_b};
}

IcpConfig VoxelPlaneConfig() {
  IcpConfig c;
  c.target_search = IcpTargetSearch::kVoxelPlanes;
  c.max_match_points = 5000;
  return c;
}

// `want` turned by angle_deg about a random axis and shifted by shift_m along a random direction
// (axis, then direction, drawn from `rng` through `n`).
Pose3 PerturbedStart(std::mt19937_64& rng, std::normal_distribution<double>& n, double angle_deg, double shift_m,
                     const Pose3& want) {
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis)), shift_m * dir) * want;
}

TEST(VoxelPlanesIcp, RoomPairFromPerturbedStartsForwardAndInverse) {
  const SimulatedRoomPair pair = MakeSimulatedRoomPair();
  const PointCloud &a = pair.a, &b = pair.b;
  const Pose3 truth = pair.T_a_b;
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const bool inverse : {false, true}) {
    const Pose3 want = inverse ? truth.Inverse() : truth;
    // From 20° / 0.3 m and 30° / 0.5 m (this seed) the iterations settle 90° off in the box-shaped
    // room (forward both, inverse 20°); the symmetry check finds the better minimum a quarter turn
    // away (SymmetryCheck.* asserts the trap without it).
    for (const auto& [angle_deg, shift] :
         std::vector<std::pair<double, double>>{{0, 0}, {10, 0.2}, {20, 0.3}, {30, 0.5}}) {
      SCOPED_TRACE((inverse ? "a onto b, " : "b onto a, ") + std::to_string(angle_deg) + " deg " +
                   std::to_string(shift) + " m");
      const Pose3 start = PerturbedStart(rng, n, angle_deg, shift, want);
      IcpConfig config = VoxelPlaneConfig();
      config.max_correspondence_m = std::max(0.5, 2.0 * shift + 0.05 * angle_deg);
      const IcpResult r = inverse ? AlignIcp(a, b, start, config) : AlignIcp(b, a, start, config);
      const double err_m = TranslationDistanceBetween(r.T_target_source, want);
      const double err_deg = RotationAngleBetween(r.T_target_source, want) * 180.0 / M_PI;
      std::printf("[ voxel planes ] %s %2.0f deg %.1f m: %s, %zu it, %.2f mm %.3f deg, cond %.3f\n",
                  inverse ? "inverse" : "forward", angle_deg, shift, ToString(r.status).c_str(), r.iterations,
                  1000 * err_m, err_deg, r.conditioning);
      EXPECT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
      // The kd-tree search's bounds (icp_test.cpp): 2 cm / 0.5°.
      EXPECT_LT(err_m, 0.02);
      EXPECT_LT(err_deg, 0.5);
    }
  }
}

TEST(VoxelPlanesIcp, BadInputIsReported) {
  const IcpConfig config = VoxelPlaneConfig();
  const PointCloud plane = SheetCloud(40, 0.05, true);
  const IcpResult p = AlignIcp(plane, plane, Pose3(Eigen::Quaterniond::Identity(), {0.02, 0.01, 0.0}), config);
  EXPECT_EQ(p.status, IcpStatus::kDegenerate) << p.reason;
  EXPECT_FALSE(p.converged);

  PointCloud line;
  for (int i = 0; i < 100; ++i) line.points.emplace_back(static_cast<float>(i) * 0.01f, 0.0f, 1.0f);
  line.width = 100;
  const IcpResult l = AlignIcp(line, line, {}, config);
  EXPECT_EQ(l.status, IcpStatus::kDegenerate) << l.reason;
  EXPECT_FALSE(l.reason.empty());

  EXPECT_EQ(AlignIcp(PointCloud{}, plane, {}, config).status, IcpStatus::kTooFewPoints);
  EXPECT_EQ(AlignIcp(plane, PointCloud{}, {}, config).status, IcpStatus::kTooFewPoints);

  const PointCloud surface = SheetCloud(30, 0.05, false);
  PointCloud far = surface;
  for (auto& q : far.points) q.x() += 50.0f;
  const IcpResult d = AlignIcp(far, surface, {}, config);
  EXPECT_EQ(d.status, IcpStatus::kNoOverlap) << d.reason;

  PointCloud with_nan = surface;
  with_nan.points[7] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const IcpResult nan = AlignIcp(with_nan, surface, Pose3(Eigen::Quaterniond::Identity(), {0.01, 0.0, 0.0}), config);
  EXPECT_TRUE(nan.converged) << nan.reason;
  EXPECT_LT(nan.T_target_source.translation.norm(), 2e-3);

  IcpConfig bad = config;
  bad.plane_cell_voxels = 0.0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  bad = config;
  bad.plane_min_points = 2;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  bad = config;
  bad.max_match_points = 3;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  bad = config;
  bad.coarse_match_points = 0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

}  // namespace
}  // namespace facet::registration

namespace facet::registration {
namespace {

// The inside of a square room (4 × 4 m, 1 m high, centred on the origin), floor and ceiling
// sampled every 5 cm, walls too: a quarter turn about the vertical maps it onto itself.
PointCloud SquareRoom() {
  PointCloud c;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 80; ++j) {
      const float x = -2.0f + 0.05f * static_cast<float>(i), y = -2.0f + 0.05f * static_cast<float>(j);
      c.points.emplace_back(x, y, -0.5f);
      c.points.emplace_back(x, y, 0.5f);
    }
  for (int i = 0; i <= 80; ++i)
    for (int k = 1; k < 20; ++k) {
      const float t = -2.0f + 0.05f * static_cast<float>(i), z = -0.5f + 0.05f * static_cast<float>(k);
      for (const float side : {-2.0f, 2.0f}) {
        c.points.emplace_back(side, t, z);
        c.points.emplace_back(t, side, z);
      }
    }
  c.width = static_cast<std::uint32_t>(c.points.size());
  return c;
}

TEST(SymmetryCheck, SquareRoomIsAmbiguousWithEitherSearch) {
  const PointCloud room = SquareRoom();
  const Pose3 start(Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ())), {0.03, -0.02, 0.01});
  for (const IcpTargetSearch search : {IcpTargetSearch::kKdTree, IcpTargetSearch::kVoxelPlanes}) {
    SCOPED_TRACE(search == IcpTargetSearch::kKdTree ? "kd-tree" : "voxel planes");
    IcpConfig config;
    config.target_search = search;
    const IcpResult r = AlignIcp(room, room, start, config);
    EXPECT_EQ(r.status, IcpStatus::kAmbiguous) << ToString(r.status) << ": " << r.reason;
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.reason.find("fits as well"), std::string::npos) << r.reason;
    EXPECT_GT(r.fit_share, 0.9);
    EXPECT_GE(r.alternative_fit_share, r.fit_share - config.symmetry_margin);
    // The pose itself is the identity: the flag says the scene cannot tell, not that ICP failed.
    EXPECT_LT(r.T_target_source.translation.norm(), 0.005);
    config.symmetry_check = false;
    const IcpResult unchecked = AlignIcp(room, room, start, config);
    EXPECT_TRUE(unchecked.converged) << unchecked.reason;
    EXPECT_EQ(unchecked.fit_share, 0.0);
  }
  IcpConfig bad;
  bad.symmetry_margin = 1.0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

TEST(SymmetryCheck, QuarterTurnTrapIsReplacedNotReportedConverged) {
  const SimulatedRoomPair pair = MakeSimulatedRoomPair();
  const PointCloud &a = pair.a, &b = pair.b;
  const Pose3 truth = pair.T_a_b;
  // The start RoomPairFromPerturbedStartsForwardAndInverse draws for its forward 20° / 0.3 m case.
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n(0.0, 1.0);
  Pose3 start;
  for (int k = 0; k < 3; ++k) start = PerturbedStart(rng, n, 20.0, 0.3, truth);
  for (const IcpTargetSearch search : {IcpTargetSearch::kVoxelPlanes, IcpTargetSearch::kKdTree}) {
    SCOPED_TRACE(search == IcpTargetSearch::kKdTree ? "kd-tree" : "voxel planes");
    IcpConfig config = VoxelPlaneConfig();
    config.target_search = search;
    config.max_correspondence_m = 1.6;
    config.symmetry_check = false;
    const IcpResult trapped = AlignIcp(b, a, start, config);
    const double trapped_deg = RotationAngleBetween(trapped.T_target_source, truth) * 180.0 / M_PI;
    config.symmetry_check = true;
    const IcpResult r = AlignIcp(b, a, start, config);
    const double err_deg = RotationAngleBetween(r.T_target_source, truth) * 180.0 / M_PI;
    std::printf("[ symmetry ] %s: unchecked %s %.1f deg off; checked %s %.3f deg, fit share %.3f (alternative %.3f)\n",
                search == IcpTargetSearch::kKdTree ? "kd-tree" : "voxel planes", ToString(trapped.status).c_str(),
                trapped_deg, ToString(r.status).c_str(), err_deg, r.fit_share, r.alternative_fit_share);
    if (search == IcpTargetSearch::kVoxelPlanes) {  // the trap (measured: 90.0° off, "converged")
      EXPECT_TRUE(trapped.converged);
      EXPECT_GT(trapped_deg, 80.0);
    }
    EXPECT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
    EXPECT_LT(TranslationDistanceBetween(r.T_target_source, truth), 0.02);
    EXPECT_LT(err_deg, 0.5);
    if (trapped_deg > 80.0) {
      EXPECT_NE(r.reason.find("replaced"), std::string::npos) << r.reason;
      EXPECT_GT(r.fit_share, r.alternative_fit_share + config.symmetry_margin);
    }
  }
}

}  // namespace
}  // namespace facet::registration
