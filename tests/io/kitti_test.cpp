#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"
#include "support/format_error.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using facet::testing::ExpectFormatError;

struct KittiFrame {
  const char* file;
  std::size_t points;
  double x_min, x_max, y_min, y_max, z_min, z_max;
};

// PROVENANCE.md of kitti-velodyne-frames.
constexpr KittiFrame kFrames[] = {
    {"000000.bin", 20285, 4.53, 73.04, -16.13, 23.59, -2.35, 2.64},
    {"000003.bin", 18911, 2.51, 79.72, -10.07, 9.68, -3.71, 2.61},
    {"000008.bin", 17238, 2.89, 76.83, -26.42, 10.28, -3.61, 2.87},
    {"000009.bin", 19411, 5.61, 79.62, -44.80, 41.86, -1.81, 2.91},
};

TEST(KittiBin, RealFramesMatchProvenance) {
  for (const KittiFrame& f : kFrames) {
    FACET_REQUIRE_SHARED(path, std::string("kitti-velodyne-frames/data/") + f.file);
    const PointCloud c = ReadKittiBin(path);
    ASSERT_EQ(c.size(), f.points) << f.file;
    EXPECT_EQ(c.width, f.points);
    EXPECT_EQ(c.CountValid(), f.points);
    const BoundingBox b = c.Bounds();
    EXPECT_NEAR(b.min.x(), f.x_min, 0.006) << f.file;
    EXPECT_NEAR(b.max.x(), f.x_max, 0.006) << f.file;
    EXPECT_NEAR(b.min.y(), f.y_min, 0.006) << f.file;
    EXPECT_NEAR(b.max.y(), f.y_max, 0.006) << f.file;
    EXPECT_NEAR(b.min.z(), f.z_min, 0.006) << f.file;
    EXPECT_NEAR(b.max.z(), f.z_max, 0.006) << f.file;
    ASSERT_EQ(c.intensity.size(), f.points);
    for (float r : c.intensity) ASSERT_TRUE(r >= 0.0f && r <= 1.0f) << r;
  }
}

TEST(KittiBin, WriteReadRoundTripSkipsInvalidPoints) {
  PointCloud c = PointCloud::Unorganized(3);
  c.points = {{1, 2, 3}, {NAN, 0, 0}, {-4.5f, 1e-3f, 7}};
  const auto dir = facet::testing::ScratchDir();
  WriteKittiBin(dir / "a.bin", c);  // no intensity: written as 0
  PointCloud back = ReadKittiBin(dir / "a.bin");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.points[1], c.points[2]);
  EXPECT_EQ(back.intensity, (std::vector<float>{0.0f, 0.0f}));
  back.intensity = {0.25f, 0.75f};
  WriteKittiBin(dir / "b.bin", back);
  const PointCloud again = ReadKittiBin(dir / "b.bin");
  EXPECT_EQ(again.points, back.points);
  EXPECT_EQ(again.intensity, back.intensity);
}

TEST(KittiBin, PartialRecordNamesByteOffset) {
  const std::string bytes(16 * 2 + 5, '\0');
  ExpectFormatError([&] { ParseKittiBin(bytes, "cut.bin"); }, "cut.bin", "byte 32");
  EXPECT_EQ(ParseKittiBin("", "empty.bin").size(), 0u);
}

TEST(KittiBinOrganized, RellisOusterScanIsColumnMajorRings) {
  FACET_REQUIRE_SHARED(path, "rellis3d-ouster-frame/data/000000.bin");
  const PointCloud c = ReadKittiBinOrganized(path, 64);
  ASSERT_EQ(c.width, 2048u);
  ASSERT_EQ(c.height, 64u);
  EXPECT_NO_THROW(c.CheckConsistent());
  EXPECT_EQ(c.size() - c.CountValid(), 52414u);  // PROVENANCE: (0,0,0) records = no return
  // Each row is one ring of constant elevation: ring 0 = +17.02°, ring 63 = -16.44°.
  auto elevation_deg = [&](std::uint32_t u, std::uint32_t v) {
    const Eigen::Vector3f& p = c.At(u, v);
    return std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180.0 / std::numbers::pi;
  };
  for (std::uint32_t v : {0u, 63u}) {
    const double expected = v == 0 ? 17.02 : -16.44;
    int checked = 0;
    for (std::uint32_t u = 0; u < c.width; ++u)
      if (c.IsValid(c.Index(u, v))) {
        ASSERT_NEAR(elevation_deg(u, v), expected, 0.01) << u << "," << v;
        ++checked;
      }
    EXPECT_GT(checked, 20);  // the top ring sees mostly sky
    EXPECT_EQ(c.ring[c.Index(5, v)], v);
  }
  // Column 512 looks along -90° azimuth (±3.5°: the Ouster's per-ring stagger).
  for (std::uint32_t v = 20; v < 40; ++v) {
    const Eigen::Vector3f& p = c.At(512, v);
    if (!c.IsValid(c.Index(512, v))) continue;
    EXPECT_NEAR(std::atan2(p.y(), p.x()) * 180.0 / std::numbers::pi, -90.0, 3.5);
  }
  double max_range = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.IsValid(i)) max_range = std::max(max_range, static_cast<double>(c.points[i].norm()));
  EXPECT_NEAR(max_range, 107.8, 0.1);
}

TEST(KittiBinOrganized, BadShapes) {
  const std::string three(16 * 3, '\0');
  ExpectFormatError([&] { ParseKittiBinOrganized(three, "odd.bin", 2); }, "odd.bin", "multiple of 2");
  ExpectFormatError([&] { ParseKittiBinOrganized("", "none.bin", 2); }, "none.bin", "no records");
  ExpectFormatError([&] { ParseKittiBinOrganized(std::string(17, '\0'), "cut.bin", 1); }, "cut.bin",
                    "byte 16");
  EXPECT_THROW(ParseKittiBinOrganized(three, "x.bin", 0), std::invalid_argument);
  const PointCloud c = ParseKittiBinOrganized(three, "zeros.bin", 3);
  EXPECT_EQ(c.width, 1u);
  EXPECT_EQ(c.height, 3u);
  EXPECT_EQ(c.CountValid(), 0u);
}

}  // namespace
}  // namespace facet::io
