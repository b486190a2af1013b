// PCD encode → parse round trips on synthetic clouds, in every encoding.
#include <gtest/gtest.h>

#include "facet/io/pcd.hpp"
#include "pcd_test_util.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using testing::ExpectSameCloud;
using testing::RichCloud;

struct Case {
  PcdEncoding encoding;
  bool organized;
};

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  static const char* const kNames[] = {"Ascii", "Binary", "Compressed"};
  return std::string(kNames[static_cast<int>(info.param.encoding)]) + (info.param.organized ? "Organized" : "Unorganized");
}

class PcdRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(PcdRoundTrip, EveryFieldSurvives) {
  const PointCloud cloud = RichCloud(GetParam().organized);
  const std::string bytes = EncodePcd(cloud, GetParam().encoding);
  const PointCloud back = ParsePcd(bytes, "mem.pcd");
  ExpectSameCloud(cloud, back, GetParam().encoding != PcdEncoding::kAscii);
  EXPECT_EQ(back.organized(), GetParam().organized);
  EXPECT_EQ(back.sensor_pose.translation, cloud.sensor_pose.translation);
  EXPECT_EQ(back.sensor_pose.rotation.coeffs(), cloud.sensor_pose.rotation.coeffs());
  // Encoding again gives the same bytes: nothing drifts.
  EXPECT_EQ(EncodePcd(back, GetParam().encoding), bytes);
}

TEST_P(PcdRoundTrip, FileOnDisk) {
  const PointCloud cloud = RichCloud(GetParam().organized, 11);
  const auto path = facet::testing::ScratchDir() / "cloud.pcd";
  WritePcd(path, cloud, GetParam().encoding);
  ExpectSameCloud(cloud, ReadPcd(path), GetParam().encoding != PcdEncoding::kAscii);
}

TEST_P(PcdRoundTrip, EmptyCloud) {
  PointCloud empty;
  const PointCloud back = ParsePcd(EncodePcd(empty, GetParam().encoding), "empty.pcd");
  EXPECT_TRUE(back.empty());
  EXPECT_EQ(back.width, 0u);
  EXPECT_EQ(back.height, 1u);
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdRoundTrip,
                         ::testing::Values(Case{PcdEncoding::kAscii, false}, Case{PcdEncoding::kAscii, true},
                                           Case{PcdEncoding::kBinary, false}, Case{PcdEncoding::kBinary, true},
                                           Case{PcdEncoding::kBinaryCompressed, false},
                                           Case{PcdEncoding::kBinaryCompressed, true}),
                         CaseName);

TEST(PcdWrite, HeaderDescribesTheFields) {
  const PointCloud cloud = RichCloud(true);
  const std::string bytes = EncodePcd(cloud, PcdEncoding::kBinary);
  const std::string header = bytes.substr(0, bytes.find("DATA binary\n"));
  EXPECT_NE(header.find("FIELDS x y z intensity normal_x normal_y normal_z label rgba ring time plane_id object_id "
                        "class offset wide curvature hist\n"),
            std::string::npos)
      << header;
  EXPECT_NE(header.find("SIZE 4 4 4 4 4 4 4 4 4 2 4 4 2 1 1 4 4 8\n"), std::string::npos) << header;
  EXPECT_NE(header.find("TYPE F F F F F F F U U U F U I U I I F F\n"), std::string::npos) << header;
  EXPECT_NE(header.find("COUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 2 1 1 3\n"), std::string::npos) << header;
  EXPECT_NE(header.find("WIDTH 7\nHEIGHT 5\n"), std::string::npos);
  EXPECT_NE(header.find("VIEWPOINT 1.25 -0.1 1e-07 0.5 -0.5 0.5 0.5\n"), std::string::npos) << header;
  EXPECT_NE(header.find("POINTS 35\n"), std::string::npos);
}

TEST(PcdWrite, AsciiUsesShortestFloatsAndNan) {
  PointCloud c = PointCloud::Unorganized(2);
  c.points[0] = Eigen::Vector3f(0.1f, -2.5f, 16777216.0f);
  c.points[1] = Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 1e-45f, 3.4028235e38f);
  const std::string s = EncodePcd(c, PcdEncoding::kAscii);
  EXPECT_NE(s.find("DATA ascii\n0.1 -2.5 16777216\nnan 1e-45 3.4028235e+38\n"), std::string::npos) << s;
}

TEST(PcdRead, MapsPclFieldNames) {
  // rgb packs 0x00RRGGBB into float bits; "_" is padding; curvature, t (integer) stay extra.
  const std::uint32_t rgb_bits = 0x00123456u;
  const float rgb = std::bit_cast<float>(rgb_bits);
  std::string s =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z _ rgb curvature ring t\nSIZE 4 4 8 1 4 4 2 4\nTYPE F F F U F F U U\n"
      "COUNT 1 1 1 3 1 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA binary\n";
  auto put = [&s](const auto& v) { s.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(1.5f);
  put(-2.0f);
  put(3.25);  // z as double
  s.append("\x01\x02\x03", 3);
  put(rgb);
  put(0.125f);
  put(std::uint16_t{17});
  put(std::uint32_t{123456789});
  const PointCloud c = ParsePcd(s, "fields.pcd");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1.5f, -2.0f, 3.25f));
  ASSERT_TRUE(c.HasRgba());
  EXPECT_EQ(c.rgba[0], 0xFF123456u);
  ASSERT_TRUE(c.HasRing());
  EXPECT_EQ(c.ring[0], 17);
  EXPECT_FALSE(c.HasTime());
  ASSERT_EQ(c.extra.size(), 2u);
  EXPECT_EQ(c.extra[0].name, "curvature");
  EXPECT_EQ(c.extra[0].values[0], 0.125);
  EXPECT_EQ(c.extra[1].name, "t");
  EXPECT_EQ(c.extra[1].type, FieldType::kUInt32);
  EXPECT_EQ(c.extra[1].values[0], 123456789.0);
}

TEST(PcdRead, OldHeaderWithoutCountAndViewpoint) {
  const std::string s = "# .PCD v.5\nVERSION .5\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\n"
                        "POINTS 2\nDATA ascii\n1 2 3\n\n4 5 6\n";
  const PointCloud c = ParsePcd(s, "old.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_TRUE(c.sensor_pose.rotation.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(PcdRead, MissingCoordinatesAreNan) {
  const std::string s = "VERSION 0.7\nFIELDS fpfh\nSIZE 4\nTYPE F\nCOUNT 3\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  const PointCloud c = ParsePcd(s, "features.pcd");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c.IsValid(0));
  ASSERT_NE(c.FindExtra("fpfh"), nullptr);
  EXPECT_EQ(c.FindExtra("fpfh")->values, (std::vector<double>{1, 2, 3}));
}

TEST(PcdRead, SixtyFourBitIntegersBecomeDoubles) {
  const std::string s = "VERSION 0.7\nFIELDS x y z stamp\nSIZE 4 4 4 8\nTYPE F F F U\nWIDTH 1\nPOINTS 1\n"
                        "DATA ascii\n0 0 0 9007199254740992\n";
  const PointCloud c = ParsePcd(s, "stamp.pcd");
  ASSERT_NE(c.FindExtra("stamp"), nullptr);
  EXPECT_EQ(c.FindExtra("stamp")->type, FieldType::kFloat64);
  EXPECT_EQ(c.FindExtra("stamp")->values[0], 9007199254740992.0);
}

TEST(PcdRead, WrittenNameWinsOverAlias) {
  // rgb comes first, but rgba is the name the writer uses: rgba fills the colour, rgb stays extra.
  const std::string s = "VERSION 0.7\nFIELDS x y z rgb rgba\nSIZE 4 4 4 4 4\nTYPE F F F F U\nWIDTH 1\nPOINTS 1\n"
                        "DATA ascii\n1 2 3 0.5 4278190335\n";
  const PointCloud c = ParsePcd(s, "alias.pcd");
  ASSERT_TRUE(c.HasRgba());
  EXPECT_EQ(c.rgba[0], 4278190335u);
  ASSERT_NE(c.FindExtra("rgb"), nullptr);
  EXPECT_EQ(c.FindExtra("rgb")->values[0], 0.5);
  ExpectSameCloud(c, ParsePcd(EncodePcd(c), "again.pcd"));
}

TEST(PcdWrite, CollidingExtraNamesAreRenamed) {
  PointCloud c = PointCloud::Unorganized(1);
  c.time = {0.25f};
  c.AddExtra("time", FieldType::kUInt32).values = {7};
  const std::string s = EncodePcd(c, PcdEncoding::kAscii);
  EXPECT_NE(s.find("FIELDS x y z time time_1\n"), std::string::npos) << s;
  const PointCloud back = ParsePcd(s, "renamed.pcd");
  EXPECT_EQ(back.time[0], 0.25f);
  ASSERT_NE(back.FindExtra("time_1"), nullptr);
  EXPECT_EQ(back.FindExtra("time_1")->values[0], 7.0);
}

}  // namespace
}  // namespace facet::io
