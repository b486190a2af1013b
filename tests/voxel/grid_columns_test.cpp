// The sparse voxel grid (keys, poses, bad poses) and the column maps on a scene of known size.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/voxel/columns.hpp"
#include "facet/voxel/voxel_grid.hpp"

namespace facet::voxel {
namespace {

TEST(VoxelGrid, InsertsTransformedPointsAndCountsThem) {
  VoxelGrid grid({0.1, 1000});
  PointCloud c = PointCloud::Unorganized(3);
  c.points[0] = {0.05f, 0.05f, 0.05f};
  c.points[1] = {0.06f, 0.01f, 0.09f};
  c.points[2] = {NAN, 0, 0};
  const Pose3 shift(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.0, -1.0, 0.0));
  const InsertResult r = grid.Insert(c, shift);
  EXPECT_EQ(r.status, InsertStatus::kOk);
  EXPECT_EQ(r.inserted, 2u);
  EXPECT_EQ(r.new_voxels, 1u);
  EXPECT_EQ(grid.Count({10, -10, 0}), 2u);
  EXPECT_EQ(grid.KeyOf({-0.01, 0, 0}).x, -1);  // floor, not truncation
  EXPECT_NEAR(grid.Center({10, -10, 0}).x(), 1.05, 1e-12);
}

TEST(VoxelGrid, BadPosesEmptyFramesAndAFullGridAreStatuses) {
  VoxelGrid grid({0.1, 2});
  PointCloud c = PointCloud::Unorganized(3);
  c.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  Pose3 nan_pose;
  nan_pose.translation.x() = NAN;
  EXPECT_EQ(grid.Insert(c, nan_pose).status, InsertStatus::kBadPose);
  Pose3 not_unit;
  not_unit.rotation.coeffs() << 0, 0, 0, 2;
  EXPECT_EQ(grid.Insert(c, not_unit).status, InsertStatus::kBadPose);
  EXPECT_EQ(grid.size(), 0u);
  EXPECT_EQ(grid.Insert(PointCloud::Organized(4, 4), Pose3{}).status, InsertStatus::kEmpty);
  const InsertResult full = grid.Insert(c, Pose3{});
  EXPECT_EQ(full.status, InsertStatus::kFull);
  EXPECT_EQ(grid.size(), 2u);
  EXPECT_EQ(grid.InsertWorld({{1e9f, 0, 0}}).out_of_range, 1u);
  EXPECT_THROW(VoxelGrid({0.0, 10}), std::invalid_argument);
}

// Flat ground at z in [0, 0.1) over 2 × 2 m and one box plant 0.3 × 0.2 × 0.5 m standing on it.
TEST(ColumnMaps, RecoverHeightDensityAndVolumeOfAKnownPlant) {
  const double s = 0.05;
  std::vector<VoxelKey> keys;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y) keys.push_back({x, y, 1});  // ground voxel layer
  for (int x = 10; x < 16; ++x)
    for (int y = 20; y < 24; ++y)
      for (int z = 2; z < 12; ++z) keys.push_back({x, y, z});  // 6 × 4 × 10 voxels
  keys.push_back({-3, 5, -2});                                 // a stray voxel below the ground
  const ColumnMaps m = ComputeColumnMaps(keys, s);
  EXPECT_EQ(m.plant_voxel_count, 6u * 4u * 10u - 6u * 4u);  // the clearance voxel above ground is ground
  EXPECT_NEAR(m.canopy_volume_m3, 216 * s * s * s, 1e-12);
  const std::size_t plant = static_cast<std::size_t>(21 - m.y0) * m.nx + static_cast<std::size_t>(12 - m.x0);
  EXPECT_EQ(m.ground_key_z[plant], 1);
  EXPECT_EQ(m.top_key_z[plant], 11);
  EXPECT_NEAR(m.height_m[plant], 10 * s, 1e-6);
  EXPECT_NEAR(m.density[plant], 0.9, 1e-6);  // 9 plant voxels over a 10-voxel span
  const std::size_t bare = static_cast<std::size_t>(5 - m.y0) * m.nx + static_cast<std::size_t>(30 - m.x0);
  EXPECT_EQ(m.height_m[bare], 0.0f);
  EXPECT_TRUE(ComputeColumnMaps({}, s).plant_keys.empty());
  ColumnMapConfig bad;
  bad.ground_quantile = 2;
  EXPECT_THROW(ComputeColumnMaps(keys, s, bad), std::invalid_argument);
  const ColumnMaps truth = ColumnMapsOfPlants({{0, 0, 3}, {0, 0, 5}, {1, 0, 2}}, s);
  EXPECT_EQ(truth.plant_voxel_count, 3u);
  EXPECT_EQ(truth.top_key_z[0], 5);
  EXPECT_NEAR(truth.density[0], 2.0 / 3.0, 1e-6);
}

}  // namespace
}  // namespace facet::voxel
