// A Douglas–Peucker shortcut that crosses a hole is undone where it crosses, not by halving τ for
// the whole polygon (outline_organized.cpp, SimplifyPart).
#include <gtest/gtest.h>

#include "facet/polygon/outline.hpp"
#include "synthetic.hpp"

namespace facet::polygon {
namespace {

// A 280×160 px rectangle with a 40×4 px bump on its bottom border, and a 20×7 px hole reaching
// from the body into the bump: at τ = 6 px the bump (4 px high) is within τ of the bottom border's
// chord, and that chord cuts through the hole.
OutlineResult BumpWithHole(const Plane& plane, double tolerance_px) {
  const PointCloud cloud = testing::PlaneCloud(320, 240, plane);
  std::vector<std::uint32_t> labels(cloud.size(), 0);
  auto fill = [&](std::uint32_t u0, std::uint32_t u1, std::uint32_t v0, std::uint32_t v1,
                  std::uint32_t label) {
    for (std::uint32_t v = v0; v < v1; ++v)
      for (std::uint32_t u = u0; u < u1; ++u) labels[cloud.Index(u, v)] = label;
  };
  fill(20, 300, 40, 200, 1);
  fill(140, 180, 200, 204, 1);
  fill(150, 170, 196, 203, 0);
  OutlineConfig config;
  config.noise_tolerance = false;
  config.simplify_pixels = tolerance_px;
  return ExtractOutlines(cloud, labels, {plane}, config);
}

TEST(OutlineRepair, AShortcutThroughAHoleIsSplitAtTheFullTolerance) {
  // Facing the camera with the normal towards it and away from it (the lift mirrors the rings).
  for (const Plane& plane : {Plane{Eigen::Vector3d(0, 0, -1), 2.0}, Plane{Eigen::Vector3d(0, 0, 1), -2.0}}) {
    SCOPED_TRACE(plane.normal.z());
    const OutlineResult traced = BumpWithHole(plane, 0.0), at6 = BumpWithHole(plane, 6.0),
                        at3 = BumpWithHole(plane, 3.0);
    for (const OutlineResult* r : {&traced, &at6, &at3}) {
      ASSERT_EQ(r->regions[0].status, OutlineStatus::kOk);
      ASSERT_EQ(r->regions[0].polygons.size(), 1u);
      EXPECT_FALSE(r->regions[0].used_grid_fallback);
      const Polygon2& p = r->regions[0].polygons[0].polygon;
      EXPECT_TRUE(IsValid(p)) << ToString(FindDefect(p));
      EXPECT_EQ(p.holes.size(), 1u);  // the hole stays, inside the outer ring
    }
    const double area = Area(traced.regions[0].polygons[0].polygon);
    EXPECT_NEAR(Area(at6.regions[0].polygons[0].polygon), area, 0.01 * area);  // max_area_change
    // τ was kept (not halved to 3 px), and the result is simpler than at 3 px, where the bump stays.
    EXPECT_EQ(at6.regions[0].tolerance, 6.0);
    EXPECT_EQ(at3.regions[0].tolerance, 3.0);
    EXPECT_LT(VertexCount(at6.regions[0].polygons[0].polygon),
              VertexCount(at3.regions[0].polygons[0].polygon));
  }
}

}  // namespace
}  // namespace facet::polygon
