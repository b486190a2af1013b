#include "facet/segmentation/region_growing.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "facet/segmentation/cell_growing.hpp"
#include "synthetic_scene.hpp"

namespace facet {
namespace {

using testing::BestOverlaps;
using testing::Render;
using testing::RoomWithBox;

constexpr double kHfov = 1.0;  // ~57°

void ExpectAllPlanesFound(const testing::SyntheticFrame& frame, const SegmentationResult& r,
                          std::size_t theta) {
  ASSERT_EQ(r.status, SegmentationStatus::kOk) << ToString(r.status);
  const auto overlaps = BestOverlaps(frame.truth, r, theta + 1);
  ASSERT_FALSE(overlaps.empty());
  for (std::size_t k = 0; k < overlaps.size(); ++k) EXPECT_GE(overlaps[k], 0.8) << "truth plane #" << k;
}

void ExpectConsistent(const PointCloud& cloud, const SegmentationResult& r, std::size_t theta) {
  ASSERT_EQ(r.labels.size(), cloud.size());
  std::vector<std::size_t> count(r.planes.size() + 1, 0);
  std::size_t unexplained = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_LE(r.labels[i], r.planes.size());
    if (!cloud.IsValid(i)) {
      EXPECT_EQ(r.labels[i], 0u) << "invalid point labelled";
      continue;
    }
    ++count[r.labels[i]];
    if (r.labels[i] == 0) ++unexplained;
  }
  EXPECT_EQ(r.unexplained_count, unexplained);
  for (std::size_t k = 0; k < r.planes.size(); ++k) {
    const SegmentedPlane& p = r.planes[k];
    EXPECT_EQ(p.point_count, count[k + 1]) << "plane " << k + 1;
    EXPECT_GT(p.point_count, theta);
    EXPECT_NEAR(p.plane.normal.norm(), 1.0, 1e-9);
    EXPECT_NEAR(p.plane.SignedDistance(p.centroid), 0.0, 1e-6);
    EXPECT_GE(p.plane.d, -1e-9) << "normal must face the sensor at the origin (n·0 + d >= 0)";
    if (k > 0) {
      EXPECT_GE(r.planes[k - 1].point_count, p.point_count) << "not sorted by size";
    }
    EXPECT_GT(p.covariance(2, 2), 0.0);
  }
}

TEST(GrowRegionsOrganized, FindsEveryPlaneOfNoisyRoomPaperThresholds) {
  const auto frame = Render(RoomWithBox(), 176, 144, kHfov, RangeNoiseModel::TimeOfFlight(), 0.02, 0.01, 1);
  const GrowConfig config;
  const SegmentationResult r = GrowRegionsOrganized(frame.cloud, config);
  ExpectAllPlanesFound(frame, r, config.thresholds.theta);
  ExpectConsistent(frame.cloud, r, config.thresholds.theta);
}

TEST(GrowRegionsOrganized, NoiseAwareFindsEveryPlaneOnKinectLikeFrame) {
  // Kinect-class range: back wall at 2.6 m.
  const auto frame = Render(RoomWithBox(0.65), 320, 240, kHfov, RangeNoiseModel::Kinect(), 0.01, 0.02, 2);
  GrowConfig config;
  config.thresholds.noise_aware = true;
  config.thresholds.noise = RangeNoiseModel::Kinect();
  const SegmentationResult r = GrowRegionsOrganized(frame.cloud, config);
  ExpectAllPlanesFound(frame, r, config.thresholds.theta);
  ExpectConsistent(frame.cloud, r, config.thresholds.theta);
}

TEST(GrowRegionsOrganized, DeterministicForAGivenSeed) {
  const auto frame = Render(RoomWithBox(), 176, 144, kHfov, RangeNoiseModel::TimeOfFlight(), 0.05, 0.01, 3);
  GrowConfig config;
  config.seed = 42;
  const auto a = GrowRegionsOrganized(frame.cloud, config);
  const auto b = GrowRegionsOrganized(frame.cloud, config);
  EXPECT_EQ(a.labels, b.labels);
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t k = 0; k < a.planes.size(); ++k) EXPECT_EQ(a.planes[k].plane.d, b.planes[k].plane.d);
}

TEST(GrowRegionsOrganized, PlaneParametersMatchTruth) {
  const auto frame = Render(RoomWithBox(), 176, 144, kHfov, RangeNoiseModel::TimeOfFlight(), 0.0, 0.0, 4);
  const auto r = GrowRegionsOrganized(frame.cloud, GrowConfig{});
  ASSERT_FALSE(r.planes.empty());
  // The largest plane is the back wall z = 4: normal (0, 0, -1) towards the camera, d = 4.
  const SegmentedPlane& wall = r.planes[0];
  EXPECT_GT(std::abs(wall.plane.normal.z()), 0.999);
  EXPECT_NEAR(std::abs(wall.plane.d), 4.0, 0.02);
  // The reported 1σ of d is consistent with the actual error (within 5σ, and not absurdly large).
  const double sigma_d = std::sqrt(wall.covariance(2, 2));
  EXPECT_LT(std::abs(std::abs(wall.plane.d) - 4.0), 5 * sigma_d + 1e-4);
  EXPECT_LT(sigma_d, 0.01);
}

TEST(GrowRegionsOrganized, SharedIntersectionPointsJoinBothPlanes) {
  const auto frame = Render(RoomWithBox(), 176, 144, kHfov, RangeNoiseModel{0.001, 0.0, 0.0}, 0.0, 0.0, 5);
  GrowConfig config;
  config.share_intersection_points = true;
  const auto r = GrowRegionsOrganized(frame.cloud, config);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  ASSERT_FALSE(r.shared.empty());
  for (const SharedPoint& s : r.shared) {
    ASSERT_GE(s.plane_id, 1u);
    ASSERT_LE(s.plane_id, r.planes.size());
    EXPECT_NE(s.plane_id, r.labels[s.index]) << "a shared membership repeats the primary label";
    const Eigen::Vector3d p = frame.cloud.points[s.index].cast<double>();
    // γ held against the plane while it grew; the final refit moves it a little.
    EXPECT_LT(std::abs(r.planes[s.plane_id - 1].plane.SignedDistance(p)), 1.25 * config.thresholds.gamma_m);
  }
}

// The cell-level grower (GrowConfig::grow_cells) on the same frames.
TEST(GrowRegionsCells, FindsEveryPlaneOfNoisyRoomsAndIsConsistent) {
  GrowConfig config;
  config.grow_cells = true;
  const auto tof = Render(RoomWithBox(), 176, 144, kHfov, RangeNoiseModel::TimeOfFlight(), 0.02, 0.01, 1);
  const SegmentationResult r = GrowRegionsOrganized(tof.cloud, config);
  ExpectAllPlanesFound(tof, r, config.thresholds.theta);
  ExpectConsistent(tof.cloud, r, config.thresholds.theta);
  const auto kinect = Render(RoomWithBox(0.65), 320, 240, kHfov, RangeNoiseModel::Kinect(), 0.01, 0.02, 2);
  config.thresholds.noise_aware = true;
  config.thresholds.noise = RangeNoiseModel::Kinect();
  const SegmentationResult k = GrowRegionsOrganized(kinect.cloud, config);
  ExpectAllPlanesFound(kinect, k, config.thresholds.theta);
  ExpectConsistent(kinect.cloud, k, config.thresholds.theta);
}

TEST(GrowRegionsCells, AReusedWorkspaceGivesTheSameLabels) {
  const auto a = Render(RoomWithBox(), 176, 144, kHfov, RangeNoiseModel::TimeOfFlight(), 0.02, 0.01, 4);
  const auto b = Render(RoomWithBox(0.65), 320, 240, kHfov, RangeNoiseModel::Kinect(), 0.01, 0.02, 5);
  GrowConfig config;
  config.grow_cells = true;
  CellGrowWorkspace workspace;
  SegmentationResult first, other, again;
  GrowRegionsCells(a.cloud, config, workspace, first);
  GrowRegionsCells(b.cloud, config, workspace, other);  // another size in between
  GrowRegionsCells(a.cloud, config, workspace, again);
  ASSERT_EQ(first.status, SegmentationStatus::kOk);
  EXPECT_EQ(again.labels, first.labels);
  ASSERT_EQ(again.planes.size(), first.planes.size());
  for (std::size_t k = 0; k < first.planes.size(); ++k) EXPECT_EQ(again.planes[k].point_count, first.planes[k].point_count);
  EXPECT_EQ(GrowRegionsOrganized(a.cloud, config).labels, first.labels) << "a fresh workspace differs";
}

TEST(GrowRegionsCells, CellSizeFollowsImageSizeAndTheta) {
  EXPECT_EQ(AutoCellSize(640, 480, 100), 8u);
  EXPECT_EQ(AutoCellSize(176, 144, 100), 4u);
  EXPECT_EQ(AutoCellSize(361, 181, 100), 4u);
  EXPECT_EQ(AutoCellSize(640, 480, 50), 4u);  // s² <= θ
  EXPECT_EQ(AutoCellSize(40, 30, 100), 2u);
  // An explicit size is used as given and still finds the room's planes.
  const auto frame = Render(RoomWithBox(), 176, 144, kHfov, RangeNoiseModel::TimeOfFlight(), 0.02, 0.01, 1);
  GrowConfig config;
  config.grow_cells = true;
  config.grow_cell_size_px = 8;
  ExpectAllPlanesFound(frame, GrowRegionsOrganized(frame.cloud, config), config.thresholds.theta);
}

TEST(GrowRegionsCells, UnorganizedCloudIsRefused) {
  PointCloud cloud;
  cloud.points.assign(200, Eigen::Vector3f(1.0f, 2.0f, 3.0f));
  cloud.width = 200;
  cloud.height = 1;
  CellGrowWorkspace workspace;
  EXPECT_THROW(GrowRegionsCells(cloud, GrowConfig{}, workspace), std::invalid_argument);
}

}  // namespace
}  // namespace facet
