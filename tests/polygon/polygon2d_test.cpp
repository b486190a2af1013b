#include "facet/polygon/polygon2d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// PointInRing (four vertices' sides at a time) against the even-odd rule one edge at a time,
// on lattice rings (probes on vertex rows: ties) and continuous ones, of every length 1–40
// (the blocks of four and the tail).
TEST(Polygon2d, PointInRingAgainstTheEvenOddRuleEdgeByEdge) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> lattice(0, 8), length(1, 40);
  std::uniform_real_distribution<double> real(-1.0, 1.0);
  auto reference = [](const Ring2& ring, const Eigen::Vector2d& p) {
    bool inside = false;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector2d& a = ring[i];
      const Eigen::Vector2d& b = ring[(i + ring.size() - 1) % ring.size()];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        inside = !inside;
    }
    return inside;
  };
  std::size_t in = 0, out = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const bool on_lattice = trial % 2 == 0;
    Ring2 ring(static_cast<std::size_t>(length(rng)));
    for (Eigen::Vector2d& x : ring)
      x = on_lattice ? Eigen::Vector2d(lattice(rng), lattice(rng)) : Eigen::Vector2d(real(rng), real(rng));
    for (int probe = 0; probe < 8; ++probe) {
      const Eigen::Vector2d p = on_lattice ? Eigen::Vector2d(lattice(rng) + 0.5, lattice(rng))
                                           : Eigen::Vector2d(real(rng), real(rng));
      const bool expected = reference(ring, p);
      ASSERT_EQ(PointInRing(ring, p), expected) << "trial " << trial << " probe " << probe;
      (expected ? in : out) += 1;
    }
  }
  EXPECT_GT(in, 3000u);
  EXPECT_GT(out, 3000u);
  EXPECT_FALSE(PointInRing(Ring2{}, Eigen::Vector2d(0, 0)));
}

// The validity sweep's bucket order with one far vertex: every other edge falls in the first
// bucket (the insertion sort's budget then hands over to a comparison sort); the answers stay.
TEST(Polygon2d, ValiditySweepWithAFarOutlierVertex) {
  Ring2 comb;  // a counter-clockwise comb of 400 teeth along x, closed through a far vertex
  for (int t = 0; t < 400; ++t) {
    comb.emplace_back(2.0 * t, 0.0);
    comb.emplace_back(2.0 * t + 1.0, 0.0);
    comb.emplace_back(2.0 * t + 1.0, 1.0);
    comb.emplace_back(2.0 * t + 2.0, 1.0);
  }
  comb.emplace_back(1e9, 2.0);
  comb.emplace_back(0.0, 2.0);
  Ring2 crossed = comb;
  crossed[402].x() = 199.5;  // a tooth's corner pulled back over the previous tooth's edge x = 200
  // Mirrored in y and reversed (still counter-clockwise), the teeth come in decreasing x: the
  // insertion sort would move every edge to the front.
  auto mirrored = [](Ring2 r) {
    for (Eigen::Vector2d& x : r) x.y() = -x.y();
    std::reverse(r.begin(), r.end());
    return r;
  };
  for (const Ring2& ring : {comb, mirrored(comb)}) {
    EXPECT_EQ(FindDefect({ring, {}}), PolygonDefect::kNone);
    EXPECT_TRUE(CrossingEdges({ring, {}}).empty());
  }
  for (const Ring2& ring : {crossed, mirrored(crossed)}) {
    EXPECT_EQ(FindDefect({ring, {}}), PolygonDefect::kIntersection);
    EXPECT_EQ(CrossingEdges({ring, {}}).size(), 4u);  // 401 crosses 399; 402 runs through 398/399's vertex
  }
}

}  // namespace
}  // namespace facet::polygon
