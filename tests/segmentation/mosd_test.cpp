// Real Kinect frames with ground truth (pcl-mOSD-kinect-objects): labels 1..9 are the table,
// label / 10 = k >= 1 is object k. The table must be one plane with >= 80 % overlap both ways;
// no object may be merged into it (at most 25 % of an object's points on the table plane).
#include <gtest/gtest.h>

#include "facet/io/pcd.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "mosd_table.hpp"
#include "support/test_data.hpp"

namespace facet {
namespace {

constexpr const char* kDir = "pcl-mOSD-kinect-objects/segmentation/mOSD/test/";

GrowConfig KinectConfig(bool cells) {
  GrowConfig config;
  config.grow_cells = cells;
  config.thresholds.noise_aware = true;
  config.thresholds.noise = RangeNoiseModel::Kinect();
  return config;
}

void CheckFrame(const std::filesystem::path& path, bool cells = false) {
  SCOPED_TRACE(path.string() + (cells ? " (cells)" : ""));
  const PointCloud cloud = io::ReadPcd(path);
  ASSERT_EQ(cloud.width, 640u);
  ASSERT_EQ(cloud.height, 480u);
  ASSERT_EQ(cloud.labels.size(), cloud.size());
  test::ExpectTableFoundAndObjectsKeptApart(cloud, GrowRegionsOrganized(cloud, KinectConfig(cells)));
}

TEST(MosdKinectFrames, TableFoundAndObjectsKeptApart) {
  for (const char* name : {"test0.pcd", "test24.pcd", "test36.pcd"}) {
    FACET_REQUIRE_SHARED(path, std::string(kDir) + name);
    CheckFrame(path);
    CheckFrame(path, true);
  }
}

TEST(MosdKinectFrames, AllFramesTableFoundAndObjectsKeptApart) {
  FACET_REQUIRE_SHARED(dir, kDir);
  std::size_t frames = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pcd") continue;
    CheckFrame(entry.path());
    CheckFrame(entry.path(), true);
    ++frames;
  }
  EXPECT_GE(frames, 30u);
}

}  // namespace
}  // namespace facet
