// PLY encode → parse round trips (vertices with every field, faces with colour and label) and
// the reading of hand-written files (polygons, other elements, type names, float colours).
#include <gtest/gtest.h>

#include "facet/io/ply.hpp"
#include "pcd_test_util.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using testing::ExpectSameCloud;

// PLY has no COUNT: a field of count 3 comes back as three fields; keep count 1 for exact trips.
PointCloud PlyCloud() {
  PointCloud c = testing::RichCloud(false);
  std::erase_if(c.extra, [](const ExtraField& f) { return f.count != 1; });
  return c;
}

TriangleMesh Mesh(bool colour, bool labels) {
  TriangleMesh m;
  m.vertices = PlyCloud();
  for (std::uint32_t t = 0; t + 2 < m.vertices.size(); t += 3) {
    m.triangles.push_back({t, t + 1, t + 2});
    if (colour) m.triangle_rgba.push_back(0xFF000000u | (t * 0x010203u));
    if (labels) m.triangle_labels.push_back(t * 1000u + 7u);
  }
  return m;
}

std::string EncodingName(const ::testing::TestParamInfo<PlyEncoding>& info) {
  static const char* const kNames[] = {"Ascii", "LittleEndian", "BigEndian"};
  return kNames[static_cast<int>(info.param)];
}

class PlyRoundTrip : public ::testing::TestWithParam<PlyEncoding> {};

TEST_P(PlyRoundTrip, MeshWithColourAndLabels) {
  const TriangleMesh m = Mesh(true, true);
  const std::string bytes = EncodePly(m, GetParam());
  const TriangleMesh back = ParsePly(bytes, "mem.ply");
  ExpectSameCloud(m.vertices, back.vertices, GetParam() != PlyEncoding::kAscii);
  EXPECT_EQ(back.triangles, m.triangles);
  EXPECT_EQ(back.triangle_rgba, m.triangle_rgba);
  EXPECT_EQ(back.triangle_labels, m.triangle_labels);
  EXPECT_EQ(EncodePly(back, GetParam()), bytes);
}

TEST_P(PlyRoundTrip, TranslucentFacesKeepAlpha) {
  TriangleMesh m = Mesh(true, false);
  m.triangle_rgba[0] = 0x80102030u;
  const TriangleMesh back = ParsePly(EncodePly(m, GetParam()), "alpha.ply");
  EXPECT_EQ(back.triangle_rgba, m.triangle_rgba);
  EXPECT_TRUE(back.triangle_labels.empty());
}

TEST_P(PlyRoundTrip, CloudFileOnDisk) {
  const PointCloud c = PlyCloud();
  const auto path = facet::testing::ScratchDir() / "cloud.ply";
  WritePly(path, c, GetParam());
  ExpectSameCloud(c, ReadPly(path), GetParam() != PlyEncoding::kAscii);
  EXPECT_TRUE(ReadPlyMesh(path).triangles.empty());
  const TriangleMesh m = Mesh(false, true);
  WritePly(path, m, GetParam());
  EXPECT_EQ(ReadPlyMesh(path).triangles, m.triangles);
}

TEST_P(PlyRoundTrip, EmptyMesh) {
  const TriangleMesh back = ParsePly(EncodePly(TriangleMesh{}, GetParam()), "empty.ply");
  EXPECT_TRUE(back.vertices.empty());
  EXPECT_TRUE(back.triangles.empty());
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PlyRoundTrip,
                         ::testing::Values(PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian,
                                           PlyEncoding::kBinaryBigEndian),
                         EncodingName);

TEST(PlyWrite, CountFieldsBecomeNumberedProperties) {
  PointCloud c = PointCloud::Unorganized(1);
  c.AddExtra("hist", FieldType::kUInt16, 2).values = {3, 4};
  const std::string s = EncodePly(TriangleMesh{c, {}, {}, {}}, PlyEncoding::kAscii);
  EXPECT_NE(s.find("property ushort hist_0\nproperty ushort hist_1\n"), std::string::npos) << s;
  EXPECT_NE(s.find("end_header\n0 0 0 3 4\n"), std::string::npos) << s;
}

TEST(PlyRead, AsciiPolygonsAreFanTriangulated) {
  const std::string s =
      "ply\r\nformat ascii 1.0\r\ncomment hand made\r\nobj_info test\r\nelement vertex 5\r\n"
      "property float32 x\r\nproperty float32 y\r\nproperty float32 z\r\nproperty uchar red\r\n"
      "property uchar green\r\nproperty uchar blue\r\nproperty list uchar int extra_list\r\n"
      "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
      "element face 3\r\nproperty list uint8 uint32 vertex_index\r\nproperty float red\r\nproperty float green\r\n"
      "property float blue\r\nproperty int plane_id\r\nend_header\r\n"
      "0 0 0 255 0 0 0\r\n1 0 0 0 255 0 2 7 8\r\n1 1 0 0 0 255 0\r\n0 1 0 1 2 3 0\r\n0.5 2 0 4 5 6 0\r\n"
      "0 1\r\n"
      "5 0 1 2 4 3 1 0.5 0 12\r\n3 0 1 2 0 0 1 -1\r\n2 0 1 0 0 0 5\r\n";
  const TriangleMesh m = ParsePly(s, "hand.ply");
  ASSERT_EQ(m.vertices.size(), 5u);
  EXPECT_EQ(m.vertices.points[4], Eigen::Vector3f(0.5f, 2, 0));
  EXPECT_EQ(m.vertices.rgba[0], 0xFFFF0000u);
  EXPECT_EQ(m.vertices.rgba[2], 0xFF0000FFu);
  using Tri = std::array<std::uint32_t, 3>;
  ASSERT_EQ(m.triangles.size(), 4u);  // pentagon → 3, triangle → 1, edge → none
  EXPECT_EQ(m.triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (Tri{0, 2, 4}));
  EXPECT_EQ(m.triangles[2], (Tri{0, 4, 3}));
  EXPECT_EQ(m.triangle_rgba[0], 0xFFFF8000u);  // float colours are 0..1
  EXPECT_EQ(m.triangle_rgba[3], 0xFF0000FFu);
  EXPECT_EQ(m.triangle_labels, (std::vector<std::uint32_t>{12, 12, 12, 0xFFFFFFFFu}));
}

TEST(PlyRead, BinaryMapsPropertyNames) {
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty float scalar_intensity\n"
      "property ushort ring\nproperty double time\nproperty short quality\nproperty uint label\nend_header\n";
  auto put = [&s](auto v) {
    char b[sizeof(v)];
    std::memcpy(b, &v, sizeof(v));
    for (std::size_t i = sizeof(v); i-- > 0;) s.push_back(b[i]);
  };
  put(1.0);
  put(2.0);
  put(-3.5);
  put(0.0f);
  put(0.6f);
  put(0.8f);
  put(42.5f);
  put(std::uint16_t{31});
  put(0.001);
  put(std::int16_t{-7});
  put(std::uint32_t{99});
  const PointCloud c = ParsePly(s, "be.ply").vertices;
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, -3.5f));
  EXPECT_EQ(c.normals[0], Eigen::Vector3f(0, 0.6f, 0.8f));
  EXPECT_EQ(c.intensity[0], 42.5f);
  EXPECT_EQ(c.ring[0], 31);
  // A double time keeps its precision as an extra field (only float32 times fill the member).
  EXPECT_FALSE(c.HasTime());
  ASSERT_NE(c.FindExtra("time"), nullptr);
  EXPECT_EQ(c.FindExtra("time")->values[0], 0.001);
  EXPECT_EQ(c.labels[0], 99u);
  ASSERT_NE(c.FindExtra("quality"), nullptr);
  EXPECT_EQ(c.FindExtra("quality")->type, FieldType::kInt16);
  EXPECT_EQ(c.FindExtra("quality")->values[0], -7.0);
}

}  // namespace
}  // namespace facet::io
