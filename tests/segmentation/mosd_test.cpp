// Real Kinect frames with ground truth (pcl-mOSD-kinect-objects): labels 1..9 are the table,
// label / 10 = k >= 1 is object k. The table must be one plane with >= 80 % overlap both ways;
// no object may be merged into it (at most 25 % of an object's points on the table plane).
#include <gtest/gtest.h>

#include <map>

#include "facet/io/pcd.hpp"
#include "facet/segmentation/region_growing.hpp"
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
  const SegmentationResult r = GrowRegionsOrganized(cloud, KinectConfig(cells));
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  std::map<std::uint32_t, std::size_t> on_table, plane_size;
  std::size_t table = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (r.labels[i] != 0) ++plane_size[r.labels[i]];
    if (cloud.labels[i] >= 1 && cloud.labels[i] <= 9) {
      ++table;
      if (r.labels[i] != 0) ++on_table[r.labels[i]];
    }
  }
  ASSERT_GT(table, 0u);
  std::uint32_t best = 0;
  std::size_t overlap = 0;
  for (const auto& [id, n] : on_table)
    if (n > overlap) std::tie(best, overlap) = std::pair{id, n};
  ASSERT_NE(best, 0u) << "no plane on the table";
  EXPECT_GE(static_cast<double>(overlap) / static_cast<double>(table), 0.8) << "table recall";
  EXPECT_GE(static_cast<double>(overlap) / static_cast<double>(plane_size[best]), 0.8) << "table precision";
  std::map<std::uint32_t, std::size_t> object, object_on_table;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.labels[i] < 10) continue;
    ++object[cloud.labels[i] / 10];
    if (r.labels[i] == best) ++object_on_table[cloud.labels[i] / 10];
  }
  for (const auto& [k, n] : object)
    EXPECT_LE(static_cast<double>(object_on_table[k]) / static_cast<double>(n), 0.25)
        << "object " << k << " merged";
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
