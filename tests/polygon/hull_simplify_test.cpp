#include <gtest/gtest.h>

#include <random>

#include "facet/polygon/convex_hull.hpp"
#include "facet/polygon/simplify.hpp"

namespace facet::polygon {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

TEST(GrahamScan, RandomPointsAreInsideAConvexCcwHull) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Eigen::Vector2d> pts(3 + trial % 200);
    for (auto& p : pts) p = {n(rng) * 3.0, n(rng)};
    const ConvexHullResult r = GrahamScan(pts);
    ASSERT_EQ(r.status, HullStatus::kOk);
    const Ring2& h = r.hull;
    ASSERT_GE(h.size(), 3u);
    EXPECT_TRUE(IsValid({h, {}})) << ToString(FindDefect({h, {}}));
    for (std::size_t i = 0; i < h.size(); ++i)  // strictly convex, counter-clockwise
      ASSERT_GT(Cross(h[i], h[(i + 1) % h.size()], h[(i + 2) % h.size()]), 0.0);
    for (const auto& p : pts)
      for (std::size_t i = 0; i < h.size(); ++i) ASSERT_GE(Cross(h[i], h[(i + 1) % h.size()], p), -1e-9);
  }
}

TEST(GrahamScan, DegenerateInputsGiveAStatus) {
  EXPECT_EQ(GrahamScan({}).status, HullStatus::kTooFewPoints);
  EXPECT_EQ(GrahamScan({{0, 0}, {1, 1}}).status, HullStatus::kTooFewPoints);
  EXPECT_EQ(GrahamScan({{1, 1}, {1, 1}, {1, 1}, {1, 1}}).status, HullStatus::kTooFewPoints);
  EXPECT_EQ(GrahamScan({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {1, 1}}).status, HullStatus::kCollinear);
  EXPECT_EQ(GrahamScan({{0, 0}, {NAN, 1}, {2, 2}}).status, HullStatus::kTooFewPoints);
  const ConvexHullResult dup = GrahamScan({{0, 0}, {0, 0}, {1, 0}, {1, 0}, {0, 1}, {0, 1}});
  ASSERT_EQ(dup.status, HullStatus::kOk);
  EXPECT_EQ(dup.hull.size(), 3u);
  // Equal polar angles keep only the farthest point (algorithm 2, line 2).
  const ConvexHullResult sq = GrahamScan({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}});
  ASSERT_EQ(sq.status, HullStatus::kOk);
  EXPECT_EQ(sq.hull.size(), 4u);
  EXPECT_DOUBLE_EQ(SignedArea(sq.hull), 4.0);
}

TEST(Simplify, DouglasPeuckerKeepsFarVerticesAndValidity) {
  // A square with noisy edges: simplification with τ above the noise gives back the 4 corners.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  Ring2 ring;
  for (int i = 0; i < 100; ++i) ring.push_back({i * 0.01, noise(rng)});
  for (int i = 0; i < 100; ++i) ring.push_back({1.0 + noise(rng), i * 0.01});
  for (int i = 0; i < 100; ++i) ring.push_back({1.0 - i * 0.01, 1.0 + noise(rng)});
  for (int i = 0; i < 100; ++i) ring.push_back({noise(rng), 1.0 - i * 0.01});
  const Ring2 s = SimplifyRing(ring, 0.05);
  EXPECT_LE(s.size(), 6u);
  EXPECT_NEAR(SignedArea(s), 1.0, 0.05);
  // A thin comb: DP at a large tolerance would cross the teeth; the result stays valid.
  Ring2 comb{{0, 0}, {10, 0}, {10, 1}};
  for (int t = 9; t >= 1; --t) {
    comb.push_back({t + 0.6, 1});
    comb.push_back({t + 0.6, 0.2});
    comb.push_back({t + 0.4, 0.2});
    comb.push_back({t + 0.4, 1});
  }
  comb.push_back({0, 1});
  Polygon2 p{comb, {}};
  ASSERT_TRUE(IsValid(p));
  for (const double tol : {0.01, 0.1, 0.5, 0.9, 2.0, 5.0}) {
    const SimplifyResult r = SimplifyPolygon(p, tol);
    EXPECT_TRUE(IsValid(r.polygon)) << tol;
  }
  EXPECT_EQ(RemoveCollinear(Ring2{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 1}}).size(), 4u);
}

}  // namespace
}  // namespace facet::polygon
