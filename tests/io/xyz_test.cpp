#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"
#include "support/format_error.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

/// Runs f, expects a FormatError whose message names `file` and contains `where`.
using facet::testing::ExpectFormatError;

TEST(Xyz, ParsesPlainColumnsCommentsAndCrLf) {
  const PointCloud c = ParseXyz("# a comment\n1 2 3\r\n\n  4\t5 6  \n", "mem.xyz");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.width, 2u);
  EXPECT_EQ(c.height, 1u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_FALSE(c.HasIntensity());
  EXPECT_TRUE(c.extra.empty());
}

TEST(Xyz, FourthColumnIsIntensityThenNumberedColumns) {
  const PointCloud c = ParseXyz("1 2 3 0.5 7 8\n", "mem.xyz");
  ASSERT_EQ(c.intensity.size(), 1u);
  EXPECT_FLOAT_EQ(c.intensity[0], 0.5f);
  ASSERT_EQ(c.extra.size(), 2u);
  EXPECT_EQ(c.extra[0].name, "col4");
  EXPECT_EQ(c.extra[1].name, "col5");
  EXPECT_EQ(c.extra[1].values[0], 8.0);
}

TEST(Xyz, CsvHeaderNamesColumns) {
  const PointCloud c = ParseXyz("X,Y,Z,label,height\n1,2,3,7,9.5\n4, 5, 6, 8, 1\n", "mem.csv");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.labels, (std::vector<std::uint32_t>{7, 8}));
  ASSERT_NE(c.FindExtra("height"), nullptr);
  EXPECT_EQ(c.FindExtra("height")->values, (std::vector<double>{9.5, 1.0}));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
}

TEST(Xyz, EmptyInputIsAnEmptyCloud) {
  const PointCloud c = ParseXyz("# nothing\n\n", "mem.xyz");
  EXPECT_TRUE(c.empty());
  EXPECT_NO_THROW(c.CheckConsistent());
}

PointCloud RichCloud() {
  PointCloud c = PointCloud::Unorganized(4);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points = {{1.25f, -2.0f, 3.0e-7f}, {nan, nan, nan}, {1e6f, 0.1f, -0.3f}, {0, 0, 0}};
  c.intensity = {0.1f, 2.0f, 3.5f, 0.0f};
  c.normals = {{0, 0, 1}, {nan, nan, nan}, {1, 0, 0}, {0, 1, 0}};
  c.labels = {1, 2, 4294967295u, 0};
  c.ring = {0, 1, 65535, 3};
  c.time = {0.0f, 0.001f, 0.002f, -1.0f};
  ExtraField& f = c.AddExtra("curvature", FieldType::kFloat32);
  f.values = {0.5, 0.25, static_cast<double>(0.1f), 0.0};
  ExtraField& d = c.AddExtra("gps_time", FieldType::kFloat64);
  d.values = {1.0e9 + 0.123456789, 2.0, 3.0, 4.0};
  return c;
}

void ExpectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(a.points[i][k]))
        EXPECT_TRUE(std::isnan(b.points[i][k]));
      else
        EXPECT_EQ(a.points[i][k], b.points[i][k]) << i;
    }
  }
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.time, b.time);
  ASSERT_EQ(a.normals.size(), b.normals.size());
  EXPECT_EQ(a.normals[0], b.normals[0]);
  EXPECT_TRUE(std::isnan(b.normals[1].x()));
  ASSERT_EQ(b.extra.size(), a.extra.size());
  for (std::size_t k = 0; k < a.extra.size(); ++k) {
    EXPECT_EQ(a.extra[k].name, b.extra[k].name);
    EXPECT_EQ(a.extra[k].values, b.extra[k].values);
    EXPECT_EQ(b.extra[k].type, FieldType::kFloat64);  // text keeps every digit of the double
  }
}

TEST(Xyz, WriteReadRoundTripIsExactForXyzAndCsv) {
  const PointCloud c = RichCloud();
  const auto dir = facet::testing::ScratchDir();
  for (const char* file : {"cloud.xyz", "cloud.csv"}) {
    WriteXyz(dir / file, c);
    const PointCloud back = ReadXyz(dir / file);
    ExpectSameCloud(c, back);
  }
  const std::string csv = ReadWholeFile(dir / "cloud.csv");
  EXPECT_EQ(csv.rfind("x,y,z,intensity,normal_x", 0), 0u) << csv.substr(0, 60);
  const std::string xyz = ReadWholeFile(dir / "cloud.xyz");
  EXPECT_EQ(xyz.rfind("# x y z intensity", 0), 0u);
}

TEST(Xyz, BadInputNamesFileAndLine) {
  ExpectFormatError([] { ParseXyz("1 2 3\n4 5\n", "bad.xyz"); }, "bad.xyz", ":2:");
  ExpectFormatError([] { ParseXyz("1 2 3\n4 5 6 7\n", "bad.xyz"); }, "bad.xyz", ":2:");
  ExpectFormatError([] { ParseXyz("1 2\n", "bad.xyz"); }, "bad.xyz", ":1:");
  ExpectFormatError([] { ParseXyz("1 2 3\n1 2 zz\n", "bad.xyz"); }, "bad.xyz", "zz");
  ExpectFormatError([] { ParseXyz("a,b,c\n1,2,3\n", "bad.csv"); }, "bad.csv", ":1:");
  ExpectFormatError([] { ParseXyz("x,y,z\n1,,3\n", "bad.csv"); }, "bad.csv", ":2:");
  ExpectFormatError([] { ParseXyz("x y z label\n1 2 3 -1\n", "bad.xyz"); }, "bad.xyz", "label");
  ExpectFormatError([] { ParseXyz("x y z label\n1 2 3 1.5\n", "bad.xyz"); }, "bad.xyz", ":2:");
  ExpectFormatError([] { ParseXyz("x y z x\n1 2 3 4\n", "bad.xyz"); }, "bad.xyz", "twice");
  ExpectFormatError([] { ParseXyz("x y z\n1 2 3\nx y z\n", "bad.xyz"); }, "bad.xyz", ":3:");
}

TEST(Xyz, MissingFileIsIoError) { EXPECT_THROW(ReadXyz("/nonexistent/facet.xyz"), IoError); }

}  // namespace
}  // namespace facet::io
