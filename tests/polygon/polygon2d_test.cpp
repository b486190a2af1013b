#include <gtest/gtest.h>

#include "facet/polygon/polygon2d.hpp"

namespace facet::polygon {
namespace {

Ring2 Square(double x0, double y0, double s, bool ccw = true) {
  Ring2 r{{x0, y0}, {x0 + s, y0}, {x0 + s, y0 + s}, {x0, y0 + s}};
  if (!ccw) std::reverse(r.begin(), r.end());
  return r;
}

TEST(Polygon2d, AreaAndOrientation) {
  Polygon2 p{Square(0, 0, 4), {Square(1, 1, 1, false)}};
  EXPECT_DOUBLE_EQ(SignedArea(p.outer), 16.0);
  EXPECT_DOUBLE_EQ(Area(p), 15.0);
  EXPECT_EQ(FindDefect(p), PolygonDefect::kNone);
  EXPECT_TRUE(PointInPolygon(p, {0.5, 0.5}));
  EXPECT_FALSE(PointInPolygon(p, {1.5, 1.5}));
  EXPECT_DOUBLE_EQ(DistanceToBoundary(p, {1.5, 1.25}), 0.25);
}

TEST(Polygon2d, Defects) {
  EXPECT_EQ(FindDefect({Ring2{{0, 0}, {1, 0}}, {}}), PolygonDefect::kTooFewVertices);
  EXPECT_EQ(FindDefect({Square(0, 0, 1, false), {}}), PolygonDefect::kWrongOrientation);
  EXPECT_EQ(FindDefect({Ring2{{0, 0}, {2, 2}, {2, 0}, {0, 2}}, {}}), PolygonDefect::kZeroArea);  // bow tie: area 0
  EXPECT_EQ(FindDefect({Ring2{{0, 0}, {3, 0}, {3, 3}, {1, -1}, {0, 3}}, {}}), PolygonDefect::kIntersection);
  EXPECT_EQ(FindDefect({Ring2{{0, 0}, {1, 0}, {1, 0}, {0, 1}}, {}}), PolygonDefect::kDuplicateVertex);
  EXPECT_EQ(FindDefect({Ring2{{0, 0}, {2, 0}, {1, 0}, {1, 1}}, {}}), PolygonDefect::kIntersection);  // spike
  EXPECT_EQ(FindDefect({Square(0, 0, 4), {Square(5, 5, 1, false)}}), PolygonDefect::kHoleOutside);
  EXPECT_EQ(FindDefect({Square(0, 0, 4), {Square(1, 1, 2, false), Square(1.5, 1.5, 0.5, false)}}),
            PolygonDefect::kHolesNested);
  EXPECT_EQ(FindDefect({Square(0, 0, 4), {Square(0, 1, 1, false)}}), PolygonDefect::kIntersection);  // touches
  EXPECT_EQ(FindDefect({Ring2{{0, 0}, {1, 0}, {NAN, 1}}, {}}), PolygonDefect::kNonFinite);
  EXPECT_EQ(ToString(PolygonDefect::kHoleOutside), "hole_outside");
}

}  // namespace
}  // namespace facet::polygon
