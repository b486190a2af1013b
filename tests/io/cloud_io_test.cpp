// Format dispatch: extension → reader / writer, magic-byte sniffing, refusals.
#include <gtest/gtest.h>

#include "facet/io/atomic_file.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/io/pcd.hpp"
#include "pcd_test_util.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using testing::ExpectFormatError;
using testing::ExpectSameCloud;

TEST(CloudIo, FormatOfEveryExtension) {
  const std::pair<const char*, const char*> cases[] = {
      {"a.pcd", "pcd"},          {"b.PLY", "ply"},        {"c.xyz", "xyz"},      {"d.txt", "xyz"},
      {"e.csv", "csv"},          {"f/000000.bin", "kitti-bin"}, {"scan000.3d", "3dtk"},
      {"oakland_part3_an_training.xyz_label_conf", "oakland"}, {"frame.dat", "sr4000"},
      {"depth_0.png", "depth-png"}, {"d.tif", "depth-tiff"}, {"d.TIFF", "depth-tiff"},
  };
  for (const auto& [path, format] : cases) EXPECT_EQ(FormatOf(path), format) << path;
  ExpectFormatError([] { FormatOf("notes.docx"); }, "notes.docx", "unknown point cloud file extension '.docx'");
  ExpectFormatError([] { FormatOf("no_extension"); }, "no_extension", "unknown");
}

TEST(CloudIo, WritableFormatsAreKnownFormats) {
  const std::vector<std::string> w = WritableFormats();
  for (const char* f : {"pcd", "ply", "xyz", "csv", "kitti-bin", "3dtk", "depth-png", "depth-tiff"})
    EXPECT_NE(std::find(w.begin(), w.end(), f), w.end()) << f;
  EXPECT_EQ(std::find(w.begin(), w.end(), "oakland"), w.end());
}

TEST(CloudIo, PcdAndPlyRoundTripByExtension) {
  const auto dir = facet::testing::ScratchDir();
  const PointCloud c = testing::RichCloud(true);
  WriteCloud(dir / "c.pcd", c);
  ExpectSameCloud(c, ReadCloud(dir / "c.pcd"));
  EXPECT_NE(ReadWholeFile(dir / "c.pcd").find("DATA binary_compressed\n"), std::string::npos);

  PointCloud flat = c;
  std::erase_if(flat.extra, [](const ExtraField& f) { return f.count != 1; });
  WriteCloud(dir / "c.ply", flat);
  EXPECT_NE(ReadWholeFile(dir / "c.ply").find("format binary_little_endian 1.0\n"), std::string::npos);
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  flat.sensor_pose = Pose3();
  ExpectSameCloud(flat, ReadCloud(dir / "c.ply"));
}

TEST(CloudIo, TextAndKittiDispatch) {
  const auto dir = facet::testing::ScratchDir();
  PointCloud c = PointCloud::Unorganized(3);
  c.points = {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(-1.5f, 0.25f, 8), Eigen::Vector3f(0, 0, 1)};
  c.intensity = {0.5f, 1.0f, 2.0f};
  for (const char* name : {"c.xyz", "c.csv", "c.bin"}) {
    SCOPED_TRACE(name);
    WriteCloud(dir / name, c);
    const PointCloud back = ReadCloud(dir / name);
    ASSERT_EQ(back.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(back.points[i].isApprox(c.points[i], 1e-6f));
  }
}

TEST(CloudIo, UnknownExtensionIsSniffed) {
  const auto dir = facet::testing::ScratchDir();
  const PointCloud c = testing::RichCloud(false);
  WriteFileAtomically(dir / "cloud.data", EncodePcd(c, PcdEncoding::kBinary));
  ExpectSameCloud(c, ReadCloud(dir / "cloud.data"));
  WriteFileAtomically(dir / "other.data", "hello\n");
  ExpectFormatError([&] { ReadCloud(dir / "other.data"); }, (dir / "other.data").string(), "unknown");
  EXPECT_THROW(ReadCloud(dir / "missing.data"), IoError);
}

TEST(CloudIo, RefusesWhatItCannotWrite) {
  const auto dir = facet::testing::ScratchDir();
  const PointCloud c = PointCloud::Unorganized(2);
  EXPECT_THROW(WriteCloud(dir / "c.xyz_label_conf", c), std::invalid_argument);
  EXPECT_THROW(WriteCloud(dir / "c.dat", c), std::invalid_argument);
  EXPECT_THROW(WriteCloud(dir / "c.png", c), std::invalid_argument);  // no intrinsics
  EXPECT_THROW(WriteCloud(dir / "c.unknown", c), FormatError);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.png"));
}

TEST(CloudIo, RealFilesByExtension) {
  FACET_REQUIRE_SHARED(pcd, "pcl-registration-pairs/test/bun4.pcd");
  EXPECT_EQ(ReadCloud(pcd).size(), 361u);
  FACET_REQUIRE_SHARED(ply, "gicp-lidar-scan-pair/small_gicp/target.ply");
  EXPECT_EQ(ReadCloud(ply).size(), 69088u);
}

}  // namespace
}  // namespace facet::io
