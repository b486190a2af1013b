#include "facet/polygon/polygon2d.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>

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

// CrossingEdges against all pairs of edges, on random lattice polygons (many crossings, touches
// and folds, exact in doubles): the edges it names are those of the pairs FindDefect rejects.
TEST(Polygon2d, CrossingEdgesAgainstEveryPair) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> coordinate(0, 6), size(3, 9), holes(0, 2);
  auto orient = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::size_t with = 0, without = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Polygon2 p;
    auto ring = [&]() {
      Ring2 r(static_cast<std::size_t>(size(rng)));
      for (Eigen::Vector2d& x : r) x = Eigen::Vector2d(coordinate(rng), coordinate(rng));
      return r;
    };
    p.outer = ring();
    for (int h = holes(rng); h > 0; --h) p.holes.push_back(ring());
    std::vector<const Ring2*> rings{&p.outer};
    for (const Ring2& h : p.holes) rings.push_back(&h);
    std::set<std::pair<std::uint32_t, std::uint32_t>> expected;
    for (std::uint32_t r = 0; r < rings.size(); ++r)
      for (std::uint32_t s = r; s < rings.size(); ++s) {
        const Ring2 &a = *rings[r], &b = *rings[s];
        for (std::uint32_t i = 0; i < a.size(); ++i)
          for (std::uint32_t j = r == s ? i + 1 : 0; j < b.size(); ++j) {
            const Eigen::Vector2d &p0 = a[i], &p1 = a[(i + 1) % a.size()], &q0 = b[j],
                                  &q1 = b[(j + 1) % b.size()];
            bool crossing;
            if (r == s && (j == i + 1 || (i == 0 && j + 1 == a.size()))) {  // adjacent: a fold back only
              if (a.size() == 3) continue;
              const bool i_first = j == i + 1;  // edge i ends where edge j starts
              const Eigen::Vector2d &u = i_first ? p0 : q0, &v = i_first ? p1 : q1, &w = i_first ? q1 : p1;
              crossing = orient(u, v, w) == 0.0 && (u - v).dot(w - v) > 0.0;
            } else {
              crossing = SegmentsIntersect(p0, p1, q0, q1);
            }
            if (crossing) {
              expected.insert({r, i});
              expected.insert({s, j});
            }
          }
      }
    const std::vector<EdgeRef> found = CrossingEdges(p);
    std::set<std::pair<std::uint32_t, std::uint32_t>> got;
    for (const EdgeRef& e : found) got.insert({e.ring, e.edge});
    ASSERT_EQ(got.size(), found.size()) << "each edge once";
    ASSERT_EQ(got, expected) << "trial " << trial;
    if (FindDefect(p) == PolygonDefect::kIntersection) {
      ASSERT_FALSE(found.empty());
    }
    (found.empty() ? without : with) += 1;
  }
  EXPECT_GT(with, 1000u);
  EXPECT_GT(without, 100u);
  EXPECT_TRUE(CrossingEdges({Ring2{{0, 0}}, {}}).empty());  // too few vertices: nothing looked at
}

}  // namespace
}  // namespace facet::polygon
