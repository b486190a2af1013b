#include "facet/scanmatch/likelihood_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <random>

namespace facet::scanmatch {
namespace {

TEST(DistanceTransform, MatchesBruteForce) {
  const int w = 23, h = 17;
  std::mt19937 rng(5);
  std::vector<unsigned char> obstacle(w * h, 0);
  for (int k = 0; k < 12; ++k) obstacle[rng() % obstacle.size()] = 1;
  const auto d2 = SquaredDistanceTransform(obstacle, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double best = 1e30;
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
          if (obstacle[v * w + u]) best = std::min(best, double((u - x) * (u - x) + (v - y) * (v - y)));
      ASSERT_DOUBLE_EQ(d2[y * w + x], best) << "cell " << x << "," << y;
    }
}

TEST(DistanceTransform, NoObstacleIsFar) {
  const auto d2 = SquaredDistanceTransform(std::vector<unsigned char>(20, 0), 5, 4);
  for (double d : d2) EXPECT_GT(d, 1e10);
}

/// A wall at x = 2 seen from the origin: points (2, y) for y in [-1, 1].
std::vector<WorldScan> Wall() {
  WorldScan s;
  for (int i = -20; i <= 20; ++i) s.points_world.emplace_back(2.0, 0.05 * i);
  return {s};
}

TEST(LikelihoodField, HighAtObstacleFallingInFreeSpace) {
  LikelihoodFieldConfig c;
  c.max_distance_m = 0.5;
  c.occluded_high = true;
  const LikelihoodField f(Wall(), c);
  ASSERT_EQ(f.status(), FieldStatus::kOk);
  EXPECT_GT(f.Value({2.0, 0.0}), 0.8);
  EXPECT_NEAR(f.Value({1.75, 0.0}), 0.5, 0.15);  // linear fall-off over 0.5 m
  EXPECT_LT(f.Value({1.3, 0.0}), 0.05);          // free space beyond max distance
  EXPECT_GT(f.Value({1.75, 0.0}), f.Value({1.5, 0.0}));
  // Occluded: behind the wall, never seen free.
  EXPECT_DOUBLE_EQ(f.Value({2.6, 0.0}), 1.0);
  c.occluded_high = false;
  const LikelihoodField g(Wall(), c);
  EXPECT_LT(g.Value({2.6, 0.0}), 0.05);
}

TEST(LikelihoodField, GradientMatchesNumericalDerivative) {
  LikelihoodFieldConfig c;
  c.max_distance_m = 0.5;
  const LikelihoodField f(Wall(), c);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.73, 0.31), Eigen::Vector2d(1.88, -0.52), Eigen::Vector2d(1.61, 0.07)}) {
    Eigen::Vector2d g;
    f.Value(p, &g);
    const double e = 1e-6;
    const double gx = (f.Value(p + Eigen::Vector2d(e, 0)) - f.Value(p - Eigen::Vector2d(e, 0))) / (2 * e);
    const double gy = (f.Value(p + Eigen::Vector2d(0, e)) - f.Value(p - Eigen::Vector2d(0, e))) / (2 * e);
    EXPECT_NEAR(g.x(), gx, 1e-4);
    EXPECT_NEAR(g.y(), gy, 1e-4);
    EXPECT_GT(g.x(), 0.0) << "the field rises towards the wall";
  }
}

// The sub-cell field measures to the wall itself: a wall at x = 2.03 (off every cell centre) has
// the value 1 on it and falls linearly with the point-to-line distance, to 1 mm, on both sides;
// the gradient is the line's normal / fall-off (±5 per metre for 0.2 m).
TEST(LikelihoodField, SubCellFieldPeaksOnTheWall) {
  WorldScan s;
  for (int i = -40; i <= 40; ++i) s.points_world.emplace_back(2.03, 0.025 * i);
  LikelihoodFieldConfig sub;
  sub.sub_cell = true;
  const LikelihoodField f({s}, sub);
  ASSERT_TRUE(f.sub_cell());
  for (const double y : {-0.31, 0.0, 0.17, 0.52}) {
    EXPECT_NEAR(f.Value({2.03, y}), 1.0, 0.005) << y;
    for (const double dx : {-0.15, -0.07, -0.02, 0.02, 0.07, 0.15}) {
      Eigen::Vector2d g;
      EXPECT_NEAR(f.Value({2.03 + dx, y}, &g), 1.0 - std::abs(dx) / 0.2, 0.005) << dx << " " << y;
      EXPECT_NEAR(g.x(), dx < 0 ? 5.0 : -5.0, 0.1) << dx << " " << y;
      EXPECT_NEAR(g.y(), 0.0, 0.1) << dx << " " << y;
    }
  }
  // The cell-centre field (the seed's grid) is off by up to half a cell next to the same wall.
  LikelihoodFieldConfig centre;
  centre.sub_cell = false;
  const LikelihoodField g({s}, centre);
  double worst = 0.0;
  for (const double dx : {-0.15, -0.07, -0.02, 0.0, 0.02, 0.07, 0.15})
    worst = std::max(worst, std::abs(g.Value({2.03 + dx, 0.1}) - (1.0 - std::abs(dx) / 0.2)));
  EXPECT_GT(worst, 0.05);
}

// Returns that do not lie on a line (clutter) count as points: the field is 1 at each, falls
// monotonically along a ray from it (the corners' tangent planes of the distance cone, blended:
// at most the true distance) and is 0 beyond the fall-off of all of them.
TEST(LikelihoodField, SubCellFieldAtIsolatedPoints) {
  WorldScan s;
  s.points_world = {{0.0, 0.0}, {1.013, 0.52}, {-0.77, 1.234}};
  LikelihoodFieldConfig sub;
  sub.sub_cell = true;
  const LikelihoodField f({s}, sub);
  ASSERT_TRUE(f.sub_cell());
  for (const auto& p : s.points_world) {
    EXPECT_NEAR(f.Value(p), 1.0, 1e-6);
    double last = 1.0;
    for (int k = 1; k <= 9; ++k) {  // up to 0.18 m, inside the 0.2 m fall-off
      const double d = 0.02 * k, v = f.Value(p + d * Eigen::Vector2d(0.6, 0.8));
      EXPECT_LT(v, last) << d;
      EXPECT_GE(v, std::max(0.0, 1.0 - d / 0.2) - 1e-9) << d;
      last = v;
    }
  }
  EXPECT_DOUBLE_EQ(f.Value({0.5, 0.6}), 0.0);  // beyond the fall-off of all three
}

TEST(LikelihoodField, EmptyAndTooLarge) {
  const LikelihoodField empty({}, {});
  EXPECT_EQ(empty.status(), FieldStatus::kNoPoints);
  EXPECT_DOUBLE_EQ(empty.Value({0, 0}), 1.0);
  WorldScan far;
  far.points_world = {{0, 0}, {1e6, 1e6}};
  EXPECT_EQ(LikelihoodField({far}, {}).status(), FieldStatus::kTooLarge);
  LikelihoodFieldConfig bad;
  bad.resolution_m = 0.0;
  EXPECT_THROW(LikelihoodField(Wall(), bad), std::invalid_argument);
}

TEST(LikelihoodField, PyramidDoublesResolution) {
  const FieldPyramid p = BuildFieldPyramid(Wall(), {}, 3);
  ASSERT_EQ(p.levels.size(), 3u);
  EXPECT_DOUBLE_EQ(p.levels[2].resolution_m(), 0.4);
  EXPECT_THROW(BuildFieldPyramid(Wall(), {}, 0), std::invalid_argument);
}

// The truncated field (a kernel stamped around each occupied cell) equals the exact distance
// transform's field on every cell, for random points and a fall-off of 2 and 3.5 cells.
TEST(LikelihoodField, TruncatedStampEqualsExactTransform) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  WorldScan scan;
  for (int i = 0; i < 300; ++i) scan.points_world.emplace_back(u(rng), u(rng));
  for (const double fall_off : {0.2, 0.35}) {
    LikelihoodFieldConfig c;
    c.max_distance_m = fall_off;
    c.margin_m = 0.0;  // the kernel reaches the grid's border
    c.sub_cell = false;  // the cell-centre field (the sub-cell one measures to the points)
    const LikelihoodField field({scan}, c);
    ASSERT_EQ(field.status(), FieldStatus::kOk);
    std::vector<unsigned char> occupied(std::size_t(field.width()) * field.height());
    for (int y = 0; y < field.height(); ++y)
      for (int x = 0; x < field.width(); ++x) occupied[std::size_t(y) * field.width() + x] = field.Cell(x, y) == 1.0;
    const std::vector<double> d2 = SquaredDistanceTransform(occupied, field.width(), field.height());
    double worst = 0.0;
    for (int y = 0; y < field.height(); ++y)
      for (int x = 0; x < field.width(); ++x) {
        const double expected = std::max(0.0, 1.0 - std::sqrt(d2[std::size_t(y) * field.width() + x]) * 0.1 / fall_off);
        worst = std::max(worst, std::abs(field.Cell(x, y) - expected));
      }
    EXPECT_LT(worst, 1e-6) << fall_off;
  }
}

}  // namespace
}  // namespace facet::scanmatch
