#include <gtest/gtest.h>

#include <random>

#include "facet/polygon/outline.hpp"
#include "facet/polygon/triangulate.hpp"
#include "synthetic.hpp"

namespace facet::polygon {
namespace {

double TriArea(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

// Areas sum to the polygon's area, every triangle is counter-clockwise and inside the polygon.
void ExpectGoodTriangulation(const Polygon2& p) {
  const Triangulation t = Triangulate(p);
  ASSERT_TRUE(t.complete);
  const auto v = FlattenVertices(p);
  double sum = 0.0;
  for (const auto& tri : t.triangles) {
    const double a = TriArea(v[tri[0]], v[tri[1]], v[tri[2]]);
    ASSERT_GE(a, 0.0);
    sum += a;
    if (a > 1e-9 * Area(p)) {
      const Eigen::Vector2d c = (v[tri[0]] + v[tri[1]] + v[tri[2]]) / 3.0;
      ASSERT_TRUE(PointInPolygon(p, c)) << c.transpose();
    }
  }
  EXPECT_NEAR(sum, Area(p), 1e-9 * std::max(1.0, Area(p)));
  EXPECT_LE(t.triangles.size(), VertexCount(p) + 2 * p.holes.size() - 2);
}

TEST(Triangulate, SquareWithTwoHoles) {
  Polygon2 p{{{0, 0}, {10, 0}, {10, 10}, {0, 10}},
             {{{1, 1}, {1, 3}, {3, 3}, {3, 1}}, {{6, 6}, {6, 8}, {9, 8}, {9, 6}}}};
  ASSERT_TRUE(IsValid(p));
  ExpectGoodTriangulation(p);
  EXPECT_EQ(Triangulate(p).triangles.size(), 12u + 2u * 2u - 2u);
}

TEST(Triangulate, HolesSharingTheRayAndAligned) {
  // Three holes in a row on the same y: bridges along the same ray must not cross.
  Polygon2 p{{{0, 0}, {20, 0}, {20, 4}, {0, 4}}, {}};
  for (int k = 0; k < 3; ++k) {
    const double x = 2 + 6 * k;
    p.holes.push_back({{x, 1}, {x, 3}, {x + 2, 3}, {x + 2, 1}});
  }
  ASSERT_TRUE(IsValid(p));
  ExpectGoodTriangulation(p);
}

// Thousands of random outlines (random blobs with holes traced on a grid).
TEST(Triangulate, RandomTracedPolygonsWithHoles) {
  std::mt19937_64 rng(11);
  const Plane plane{Eigen::Vector3d(0, 0, -1), 2.0};
  const PointCloud cloud = testing::PlaneCloud(64, 48, plane);
  std::size_t polygons = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto labels = testing::RandomBlobs(64, 48, 3, rng);
    OutlineConfig config;
    config.min_polygon_area_m2 = 0.0;
    config.min_hole_area_m2 = 0.0;
    config.noise_tolerance = trial % 4 == 3;  // else a fixed τ: unsimplified or 1.5 px
    config.simplify_pixels = trial % 2 == 0 ? 0.0 : 1.5;
    const OutlineResult r = ExtractOutlines(cloud, labels, {plane, plane, plane}, config);
    for (const PlanarPolygon& p : r.AllPolygons()) {
      ++polygons;
      ASSERT_TRUE(IsValid(p.polygon)) << ToString(FindDefect(p.polygon));
      ExpectGoodTriangulation(p.polygon);
    }
  }
  EXPECT_GT(polygons, 1000u);
}

}  // namespace
}  // namespace facet::polygon
