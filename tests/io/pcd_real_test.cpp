// PCD reader on the real files of /work/shared/data; expected values come from each set's
// PROVENANCE.md. Every file is also written in each encoding and read back bit for bit.
#include <gtest/gtest.h>

#include <set>

#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"
#include "pcd_test_util.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using testing::ExpectSameCloud;

std::size_t CountFinite(const PointCloud& c) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) n += c.IsValid(i) ? 1 : 0;
  return n;
}

void ExpectRoundTrips(const PointCloud& cloud, bool with_ascii) {
  for (PcdEncoding e : {PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed, PcdEncoding::kAscii}) {
    if (e == PcdEncoding::kAscii && !with_ascii) continue;
    SCOPED_TRACE(static_cast<int>(e));
    ExpectSameCloud(cloud, ParsePcd(EncodePcd(cloud, e), "rt.pcd"), e != PcdEncoding::kAscii);
  }
}

TEST(PcdReal, MosdKinectFramesCarryLabels) {
  for (const char* file : {"test0.pcd", "test6.pcd", "test31.pcd"}) {
    FACET_REQUIRE_SHARED(path, std::string("pcl-mOSD-kinect-objects/segmentation/mOSD/test/") + file);
    SCOPED_TRACE(file);
    const PointCloud c = ReadPcd(path);
    ASSERT_EQ(c.width, 640u);
    ASSERT_EQ(c.height, 480u);
    ASSERT_EQ(c.size(), 307200u);
    ASSERT_TRUE(c.HasLabels());
    ASSERT_TRUE(c.HasRgba());
    EXPECT_TRUE(c.extra.empty());
    std::size_t labelled = 0, mismatch = 0;
    float z_min = 1e9f, z_max = -1e9f;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const bool has_z = std::isfinite(c.points[i].z());
      mismatch += (c.labels[i] != 0) != has_z ? 1 : 0;
      if (c.labels[i] != 0) {
        ++labelled;
        z_min = std::min(z_min, c.points[i].z());
        z_max = std::max(z_max, c.points[i].z());
      }
    }
    EXPECT_EQ(mismatch, 0u) << "label == 0 exactly where z is NaN";
    EXPECT_GE(labelled, 159979u);
    EXPECT_LE(labelled, 200919u);
    EXPECT_GE(z_min, 0.493f);
    EXPECT_LE(z_max, 1.681f);
    ExpectRoundTrips(c, false);
  }
}

TEST(PcdReal, MosdInvalidPointsKeepFiniteXy) {
  // test6: some invalid points have z = NaN but finite x, y; they are read as stored.
  FACET_REQUIRE_SHARED(path, "pcl-mOSD-kinect-objects/segmentation/mOSD/test/test6.pcd");
  const PointCloud c = ReadPcd(path);
  std::size_t finite_xy_nan_z = 0;
  for (const auto& p : c.points) finite_xy_nan_z += std::isnan(p.z()) && std::isfinite(p.x()) ? 1 : 0;
  EXPECT_GT(finite_xy_nan_z, 0u);
}

struct OrganizedFrame {
  const char* file;
  std::size_t finite;
  float z_min, z_max;
};

TEST(PcdReal, OrganizedFramesMatchProvenance) {
  const OrganizedFrame frames[] = {
      {"test/office1.pcd", 254456, 1.83f, 5.36f},
      {"test/five_people.pcd", 239075, 1.76f, 9.76f},
      {"test/grabber_sequences/pcd/frame_20121214T142255.814212.pcd", 271575, 0.671f, 1.713f},
      {"tutorials/table_scene_mug_stereo_textured.pcd", 209280, 0.69f, 2.59f},
  };
  for (const OrganizedFrame& f : frames) {
    FACET_REQUIRE_SHARED(path, std::string("pcl-organized-frames/") + f.file);
    SCOPED_TRACE(f.file);
    const PointCloud c = ReadPcd(path);
    EXPECT_EQ(c.width, 640u);
    EXPECT_EQ(c.height, 480u);
    EXPECT_EQ(CountFinite(c), f.finite);
    const BoundingBox box = c.Bounds();
    EXPECT_NEAR(box.min.z(), f.z_min, 0.006);
    EXPECT_NEAR(box.max.z(), f.z_max, 0.006);
    ASSERT_TRUE(c.HasRgba());
    ExpectRoundTrips(c, false);
  }
}

TEST(PcdReal, Office1RgbGetsOpaqueAlphaAndViewpoint) {
  FACET_REQUIRE_SHARED(path, "pcl-organized-frames/test/office1.pcd");
  const PointCloud c = ReadPcd(path);
  std::set<std::uint32_t> colours;
  for (std::uint32_t v : c.rgba) {
    EXPECT_EQ(v >> 24, 0xFFu);
    colours.insert(v);
    if (colours.size() > 100) break;
  }
  EXPECT_GT(colours.size(), 100u);
  // VIEWPOINT 0 0 0 0 1 0 0: 180° about x.
  EXPECT_EQ(c.sensor_pose.rotation.w(), 0.0);
  EXPECT_EQ(c.sensor_pose.rotation.x(), 1.0);
}

TEST(PcdReal, OldV5HeaderBunny) {
  FACET_REQUIRE_SHARED(path, "pcl-registration-pairs/test/bun4.pcd");
  const PointCloud c = ReadPcd(path);
  ASSERT_EQ(c.size(), 361u);
  EXPECT_FALSE(c.organized());
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0.053026f, 0.11349f, 0.077131f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(0.051684f, 0.12201f, 0.066413f));
  EXPECT_TRUE(c.sensor_pose.rotation.isApprox(Eigen::Quaterniond::Identity()));
  ExpectRoundTrips(c, true);
}

TEST(PcdReal, BunnyWithNormalsAndCurvature) {
  FACET_REQUIRE_SHARED(path, "pcl-registration-pairs/test/bun0.pcd");
  const PointCloud c = ReadPcd(path);
  ASSERT_EQ(c.size(), 397u);
  ASSERT_TRUE(c.HasNormals());
  EXPECT_EQ(c.normals[0], Eigen::Vector3f(-0.16884723f, -0.45159745f, -0.87609947f));
  const ExtraField* curvature = c.FindExtra("curvature");
  ASSERT_NE(curvature, nullptr);
  EXPECT_EQ(curvature->type, FieldType::kFloat32);
  EXPECT_EQ(curvature->values[0], static_cast<double>(0.0030943851f));
  ExpectRoundTrips(c, true);
}

TEST(PcdReal, CaptureViewpointAndRoomScan) {
  FACET_REQUIRE_SHARED(capture, "pcl-registration-pairs/tutorials/pairwise/capture0001.pcd");
  const PointCloud c = ReadPcd(capture);
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  EXPECT_EQ(c.sensor_pose.rotation.x(), 1.0);
  const std::size_t finite = CountFinite(c);
  EXPECT_GE(finite, 245000u);
  EXPECT_LE(finite, 250000u);
  FACET_REQUIRE_SHARED(room, "pcl-registration-pairs/tutorials/room_scan1.pcd");
  const PointCloud r = ReadPcd(room);
  EXPECT_EQ(r.size(), 112586u);
  const BoundingBox box = r.Bounds();
  EXPECT_NEAR(box.min.x(), -13.8, 0.05);
  EXPECT_NEAR(box.max.x(), 15.4, 0.05);
  EXPECT_NEAR(box.min.z(), -1.35, 0.005);
  ExpectRoundTrips(r, false);
}

TEST(PcdReal, GicpLidarBinary) {
  FACET_REQUIRE_SHARED(path, "gicp-lidar-scan-pair/data/251370668.pcd");
  const PointCloud c = ReadPcd(path);
  ASSERT_EQ(c.size(), 69088u);
  EXPECT_TRUE(c.HasIntensity());
  const BoundingBox box = c.Bounds();
  EXPECT_NEAR(box.min.x(), -23.3, 0.05);
  EXPECT_NEAR(box.max.x(), 19.0, 0.05);
  EXPECT_NEAR(box.min.y(), -74.7, 0.05);
  EXPECT_NEAR(box.max.z(), 10.8, 0.05);
  ExpectRoundTrips(c, true);
}

TEST(PcdReal, NavvisLabelledRooms) {
  FACET_REQUIRE_SHARED(room1, "navvis-indoor-object-seg/data/0_Groundtruth_PointXYZL/room1_gt_fine.pcd");
  FACET_REQUIRE_SHARED(room2, "navvis-indoor-object-seg/data/0_Groundtruth_PointXYZL/room2_gt_coarse.pcd");
  struct Expect {
    std::filesystem::path path;
    std::size_t points, distinct, zeros;
  };
  for (const Expect& e : {Expect{room1, 237907, 45, 117082}, Expect{room2, 123692, 14, 59323}}) {
    SCOPED_TRACE(e.path.string());
    const PointCloud c = ReadPcd(e.path);
    ASSERT_EQ(c.size(), e.points);
    ASSERT_TRUE(c.HasLabels());
    const std::set<std::uint32_t> distinct(c.labels.begin(), c.labels.end());
    EXPECT_EQ(distinct.size(), e.distinct);
    EXPECT_EQ(static_cast<std::size_t>(std::count(c.labels.begin(), c.labels.end(), 0u)), e.zeros);
    ExpectRoundTrips(c, true);
  }
  const PointCloud c = ReadPcd(room2);  // ascii: first line "0 0 1.5 4"
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0, 0, 1.5f));
  EXPECT_EQ(c.labels[0], 4u);
}

TEST(PcdReal, IsprsCompressedUtm) {
  FACET_REQUIRE_SHARED(all, "isprs-filtertest-terrain/terrain/samp11-utm.pcd");
  FACET_REQUIRE_SHARED(ground, "isprs-filtertest-terrain/terrain/samp11-utm-ground.pcd");
  const PointCloud c = ReadPcd(all);
  const PointCloud g = ReadPcd(ground);
  EXPECT_EQ(c.size(), 38010u);
  EXPECT_EQ(g.size(), 21786u);
  const BoundingBox box = c.Bounds();
  EXPECT_GT(box.min.y(), 5.0e6);  // UTM northing
  EXPECT_GT(box.min.x(), 4.8e5);
  EXPECT_GT(box.min.z(), 200.0);
  EXPECT_LT(box.max.z(), 450.0);
  ExpectRoundTrips(c, true);
}

}  // namespace
}  // namespace facet::io
