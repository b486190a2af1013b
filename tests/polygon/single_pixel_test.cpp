// Single-pixel rings (isolated pixels, one-pixel holes) dropped while tracing when their pixel
// square certainly lifts below the area filter (SinglePixelDrop, outline_organized.cpp): the rule's
// boundary, and the status of a region that has nothing else.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "facet/polygon/outline.hpp"
#include "synthetic.hpp"

namespace facet::polygon {
namespace {

// The plane area [m²] of pixel (u, v)'s square, its four corners lifted along the camera's rays
// (a homography maps the square to the quadrilateral of its lifted corners).
double LiftedPixelArea(const PointCloud& cloud, const Plane& plane, int u, int v) {
  const PlaneFrame frame = PlaneFrame::Of(plane);
  std::array<Eigen::Vector2d, 4> q;
  const std::array<std::array<double, 2>, 4> corners{{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}};
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d dir = cloud.intrinsics->RayThroughPixel(u + corners[k][0], v + corners[k][1]);
    const double t = -plane.d / plane.normal.dot(dir);
    q[k] = frame.ToPlane(t * dir);
  }
  return std::abs(SignedArea(std::span<const Eigen::Vector2d>(q.data(), q.size())));
}

std::size_t Holes(const std::vector<PlanarPolygon>& polygons) {
  std::size_t n = 0;
  for (const PlanarPolygon& p : polygons) n += p.polygon.holes.size();
  return n;
}

// A tilted plane (the pixel footprint varies across the image and across each pixel), a
// rectangle of label 1 with a one-pixel hole G, and an isolated pixel F outside it. With the area
// filter just below the lifted area of the pixel's square the ring stays; just above it, it goes
// (the drop may only remove what the filter removes anyway).
TEST(SinglePixelRings, KeptJustBelowTheirAreaAndDroppedJustAbove) {
  const Plane plane = Plane::FromPointNormal({0, 0, 2.0}, Eigen::Vector3d(0.5, -0.6, -1.0).normalized());
  const PointCloud cloud = testing::PlaneCloud(160, 120, plane);
  std::vector<std::uint32_t> labels(cloud.size(), 0);
  for (std::uint32_t v = 20; v < 100; ++v)
    for (std::uint32_t u = 15; u < 130; ++u) labels[cloud.Index(u, v)] = 1;
  const int gu = 70, gv = 50, fu = 145, fv = 60;
  labels[cloud.Index(gu, gv)] = 0;
  labels[cloud.Index(fu, fv)] = 1;
  const double hole_area = LiftedPixelArea(cloud, plane, gu, gv);
  const double island_area = LiftedPixelArea(cloud, plane, fu, fv);
  ASSERT_GT(hole_area, 0.0);
  ASSERT_GT(island_area, 0.0);
  OutlineConfig config;
  config.min_polygon_area_m2 = 0.999 * island_area;
  config.min_hole_area_m2 = 0.999 * hole_area;
  const auto kept = ExtractOutlines(cloud, labels, {plane}, config).AllPolygons();
  EXPECT_EQ(kept.size(), 2u);  // the rectangle and the island
  EXPECT_EQ(Holes(kept), 1u);
  for (const PlanarPolygon& p : kept) EXPECT_TRUE(IsValid(p.polygon));
  config.min_polygon_area_m2 = 1.001 * island_area;
  config.min_hole_area_m2 = 1.001 * hole_area;
  const auto dropped = ExtractOutlines(cloud, labels, {plane}, config).AllPolygons();
  EXPECT_EQ(dropped.size(), 1u);
  EXPECT_EQ(Holes(dropped), 0u);
  // The rectangle is the one traced without the two pixels.
  std::vector<std::uint32_t> clean = labels;
  clean[cloud.Index(gu, gv)] = 1;
  clean[cloud.Index(fu, fv)] = 0;
  const auto reference = ExtractOutlines(cloud, clean, {plane}, config).AllPolygons();
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].polygon.outer, reference[0].polygon.outer);
}

// Two isolated pixels that touch at a corner (saddle corners move 1/64 px) and a one-pixel hole
// whose diagonal neighbour is also a hole pixel (a two-pixel hole: not a single-pixel ring, it is
// traced): both kept or dropped by the filter exactly like rings that are walked.
TEST(SinglePixelRings, DiagonalNeighboursAndTwoPixelHoles) {
  const Plane plane = Plane::FromPointNormal({0, 0, 1.5}, Eigen::Vector3d(0.0, 0.0, -1.0));
  const PointCloud cloud = testing::PlaneCloud(120, 90, plane);
  std::vector<std::uint32_t> labels(cloud.size(), 0);
  for (std::uint32_t v = 10; v < 80; ++v)
    for (std::uint32_t u = 10; u < 90; ++u) labels[cloud.Index(u, v)] = 1;
  labels[cloud.Index(40, 40)] = 0;  // a two-pixel hole, diagonal
  labels[cloud.Index(41, 41)] = 0;
  labels[cloud.Index(100, 30)] = 1;  // two islands touching at a corner
  labels[cloud.Index(101, 31)] = 1;
  const double pixel = LiftedPixelArea(cloud, plane, 100, 30);  // a facing plane: every pixel alike
  OutlineConfig config;
  config.min_polygon_area_m2 = 0.5 * pixel;  // each island (just under 1 px) stays
  config.min_hole_area_m2 = 1.5 * pixel;     // the two-pixel hole (≈ 2 px) stays
  const auto kept = ExtractOutlines(cloud, labels, {plane}, config).AllPolygons();
  EXPECT_EQ(kept.size(), 3u);
  EXPECT_EQ(Holes(kept), 1u);
  config.min_polygon_area_m2 = 1.01 * pixel;
  config.min_hole_area_m2 = 2.5 * pixel;
  const auto dropped = ExtractOutlines(cloud, labels, {plane}, config).AllPolygons();
  EXPECT_EQ(dropped.size(), 1u);
  EXPECT_EQ(Holes(dropped), 0u);
}

// A region made only of isolated pixels, each below the polygon filter: every ring is dropped
// while tracing, and the region says so (too small), as when its rings were walked and skipped.
TEST(SinglePixelRings, ARegionOfOnlyDroppedPixelsIsTooSmall) {
  const Plane plane = Plane::FromPointNormal({0, 0, 2.5}, Eigen::Vector3d(0.2, 0.1, -1.0).normalized());
  const PointCloud cloud = testing::PlaneCloud(160, 120, plane);
  std::vector<std::uint32_t> labels(cloud.size(), 0);
  for (std::uint32_t k = 0; k < 12; ++k) labels[cloud.Index(10 + 11 * k, 15 + 7 * k)] = 1;
  for (std::uint32_t v = 40; v < 80; ++v)  // a real second region
    for (std::uint32_t u = 40; u < 120; ++u) labels[cloud.Index(u, v)] = 2;
  ASSERT_LT(LiftedPixelArea(cloud, plane, 10, 15), OutlineConfig{}.min_polygon_area_m2);
  const OutlineResult result = ExtractOutlines(cloud, labels, {plane, plane});
  ASSERT_EQ(result.regions.size(), 2u);
  EXPECT_EQ(result.regions[0].status, OutlineStatus::kTooSmall);
  EXPECT_TRUE(result.regions[0].polygons.empty());
  EXPECT_FALSE(result.regions[0].used_grid_fallback);
  EXPECT_EQ(result.regions[1].status, OutlineStatus::kOk);
  EXPECT_EQ(result.regions[1].polygons.size(), 1u);
}

}  // namespace
}  // namespace facet::polygon
