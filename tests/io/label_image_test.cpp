// Label pictures: PNG encoding (header fields), organized pixel-for-pixel colours, the panorama of
// an unorganized cloud, and bad input.
#include "facet/io/label_image.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace facet::io {
namespace {

std::uint32_t BigEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<std::uint8_t>(bytes[at + k]);
  return v;
}

TEST(LabelImage, PngHeaderNamesSizeAndRgb) {
  RgbImage image{7, 3, std::vector<std::uint8_t>(7 * 3 * 3, 200)};
  const std::string png = EncodePngRgb(image);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(png, 16), 7u);
  EXPECT_EQ(BigEndian32(png, 20), 3u);
  EXPECT_EQ(static_cast<int>(png[24]), 8);  // bit depth
  EXPECT_EQ(static_cast<int>(png[25]), 2);  // colour type RGB
  image.rgb.pop_back();
  EXPECT_THROW(EncodePngRgb(image), std::invalid_argument);
}

TEST(LabelImage, ColoursAreDistinctAndFixed) {
  std::set<std::array<std::uint8_t, 3>> seen;
  for (std::uint32_t l = 1; l <= 24; ++l) seen.insert(LabelColour(l, true));
  EXPECT_EQ(seen.size(), 24u);
  EXPECT_EQ(LabelColour(0, true), (std::array<std::uint8_t, 3>{90, 90, 90}));
  EXPECT_EQ(LabelColour(5, false), (std::array<std::uint8_t, 3>{0, 0, 0}));
  EXPECT_EQ(LabelColour(3, true), LabelColour(3, true));
}

TEST(LabelImage, OrganizedCloudIsPaintedPixelForPixel) {
  PointCloud c;
  c.width = 4;
  c.height = 2;
  c.points.assign(8, Eigen::Vector3f(0, 0, 1));
  c.points[5] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const std::vector<std::uint32_t> labels{1, 1, 2, 2, 0, 0, 3, 3};
  const RgbImage image = RenderLabels(c, labels);
  ASSERT_EQ(image.width, 4u);
  ASSERT_EQ(image.height, 2u);
  auto at = [&](std::size_t i) {
    return std::array<std::uint8_t, 3>{image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]};
  };
  EXPECT_EQ(at(0), LabelColour(1, true));
  EXPECT_EQ(at(3), LabelColour(2, true));
  EXPECT_EQ(at(4), LabelColour(0, true));
  EXPECT_EQ(at(5), LabelColour(0, false));
  EXPECT_EQ(at(7), LabelColour(3, true));
}

TEST(LabelImage, UnorganizedCloudBecomesAPanorama) {
  // A flat ring of points around the origin (radius 5 m, spread mostly in x and y): two labels,
  // one per half. The panorama's middle row must show both colours.
  PointCloud c;
  std::vector<std::uint32_t> labels;
  for (int k = 0; k < 3600; ++k) {
    const double a = 2 * std::numbers::pi * k / 3600.0;
    for (double z : {-0.2, 0.0, 0.2}) {
      c.points.emplace_back(static_cast<float>(5 * std::cos(a)), static_cast<float>(5 * std::sin(a)), static_cast<float>(z));
      labels.push_back(a < std::numbers::pi ? 1u : 2u);
    }
  }
  c.width = static_cast<std::uint32_t>(c.size());
  LabelImageConfig config;
  config.panorama_width = 360;
  config.panorama_height = 60;
  const RgbImage image = RenderLabels(c, labels, config);
  ASSERT_EQ(image.width, 360u);
  std::set<std::array<std::uint8_t, 3>> middle;
  const std::size_t row = 30;
  for (std::size_t u = 0; u < image.width; ++u) {
    const std::size_t i = row * image.width + u;
    middle.insert({image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]});
  }
  EXPECT_TRUE(middle.count(LabelColour(1, true)));
  EXPECT_TRUE(middle.count(LabelColour(2, true)));
  const std::size_t top = 0;
  EXPECT_EQ(image.rgb[3 * top], 0) << "nothing at 60° elevation";
}

TEST(LabelImage, RejectsMismatchedInput) {
  PointCloud c;
  c.points.assign(3, Eigen::Vector3f::Zero());
  c.width = 3;
  EXPECT_THROW(RenderLabels(c, {1, 2}), std::invalid_argument);
  LabelImageConfig bad;
  bad.panorama_width = 2;
  EXPECT_THROW(RenderLabels(c, {1, 2, 3}, bad), std::invalid_argument);
  bad = {};
  bad.min_elevation_deg = 10;
  bad.max_elevation_deg = 5;
  EXPECT_THROW(RenderLabels(c, {1, 2, 3}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace facet::io

namespace facet::io {
namespace {

TriangleMesh Square(double z, std::uint32_t label, double half) {
  TriangleMesh m;
  m.vertices.points = {Eigen::Vector3f(static_cast<float>(-half), static_cast<float>(-half), static_cast<float>(z)),
                       Eigen::Vector3f(static_cast<float>(half), static_cast<float>(-half), static_cast<float>(z)),
                       Eigen::Vector3f(static_cast<float>(half), static_cast<float>(half), static_cast<float>(z)),
                       Eigen::Vector3f(static_cast<float>(-half), static_cast<float>(half), static_cast<float>(z))};
  m.vertices.width = 4;
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.triangle_labels = {label, label};
  return m;
}

TEST(MeshImage, NearerTriangleHidesTheFartherOne) {
  const CameraIntrinsics k{100, 100, 100.0, 100.0, 49.5, 49.5};
  // Far square (label 1, z = 4, half 2 → fills ±50 px: the whole image), near square (label 2,
  // z = 1, half 0.1 → ±10 px around the centre).
  TriangleMesh mesh = Square(4.0, 1, 2.0);
  const TriangleMesh near = Square(1.0, 2, 0.1);
  for (const auto& p : near.vertices.points) mesh.vertices.points.push_back(p);
  mesh.vertices.width = 8;
  for (auto t : near.triangles) mesh.triangles.push_back({t[0] + 4, t[1] + 4, t[2] + 4});
  mesh.triangle_labels.insert(mesh.triangle_labels.end(), {2, 2});
  const RgbImage image = RenderMeshLabels(mesh, k);
  auto at = [&](std::size_t u, std::size_t v) {
    const std::size_t i = v * image.width + u;
    return std::array<std::uint8_t, 3>{image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]};
  };
  EXPECT_EQ(at(50, 50), LabelColour(2, true));
  EXPECT_EQ(at(5, 5), LabelColour(1, true));
  EXPECT_EQ(at(50, 65), LabelColour(1, true));
  // Behind the camera: nothing drawn.
  const RgbImage empty = RenderMeshLabels(Square(-1.0, 3, 1.0), k);
  EXPECT_EQ(std::count(empty.rgb.begin(), empty.rgb.end(), 0), static_cast<std::ptrdiff_t>(empty.rgb.size()));
  EXPECT_THROW(RenderMeshLabels(mesh, CameraIntrinsics{}), std::invalid_argument);
}

}  // namespace
}  // namespace facet::io
