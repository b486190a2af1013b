// The unorganized flattest-first seed order (src/segmentation/detail/neighborhoods.hpp): λ1's
// lower bound never exceeds the solved λ1, and the lazy order (eigen solves only for points still
// free at their turn) makes the same calls as the eagerly sorted list.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../../src/segmentation/detail/neighborhoods.hpp"

namespace facet::detail {
namespace {

LocalMoments MomentsOf(const std::vector<Eigen::Vector3f>& q) {
  LocalMoments m(q.front());
  for (const Eigen::Vector3f& p : q) m.Add(p);
  return m;
}

// Nine points around `centre`: spread (a, b, c) along three random orthogonal axes, so the exact
// eigenvalues are about a², b², c² (a plane for c << a, b; a line for b, c << a; a blob for all equal).
std::vector<Eigen::Vector3f> Patch(std::mt19937& rng, const Eigen::Vector3f& centre, float a, float b,
                                   float c) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  Eigen::Matrix3f axes =
      Eigen::Quaternionf(Eigen::Vector4f(g(rng), g(rng), g(rng), g(rng)).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3f> q;
  for (int t = 0; t < 9; ++t)
    q.push_back(centre + axes.col(0) * (a * g(rng)) + axes.col(1) * (b * g(rng)) +
                axes.col(2) * (c * g(rng)));
  return q;
}

TEST(FlattestFirstBound, NeverAboveTheSolvedEigenvalue) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> offset(-1000.0f, 1000.0f);
  std::uniform_real_distribution<float> log_scale(-9.0f, 1.0f);
  int tight = 0, flat = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const Eigen::Vector3f centre(trial % 3 == 0 ? Eigen::Vector3f::Zero()
                                                : Eigen::Vector3f(offset(rng), offset(rng), offset(rng)));
    const float a = std::pow(10.0f, log_scale(rng));
    const float ratios[] = {1.0f, 0.5f, 1e-1f, 1e-2f, 1e-4f, 0.0f};
    const float b = a * ratios[trial % 6];
    const float c = b * ratios[(trial / 6) % 6];
    const LocalMoments m = MomentsOf(Patch(rng, centre, a, b, c));
    const double bound = LowestEigenvalueLowerBound(m);
    const double exact = LowestEigenvalue(m);
    ASSERT_GE(bound, 0.0);
    ASSERT_LE(static_cast<float>(bound), static_cast<float>(exact))
        << "trial " << trial << " a " << a << " b " << b << " c " << c << " bound " << bound << " λ1 "
        << exact;
    // A flat patch near the origin (thickness 10⁻² of the width): the bound is within 5 %.
    if (centre.isZero() && b == a && c == b * 1e-2f && a > 1e-4f) {
      ++flat;
      if (bound >= 0.95 * exact) ++tight;
    }
  }
  EXPECT_GT(flat, 100);
  EXPECT_EQ(tight, flat);
}

// Symmetric sets (±a, ±b, ±c along rotated axes): exact double and triple eigenvalues, where
// the closed-form solve is least accurate.
TEST(FlattestFirstBound, NeverAboveTheSolvedEigenvalueAtRepeatedEigenvalues) {
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> log_ratio(-4.0f, 0.0f);
  for (int trial = 0; trial < 100000; ++trial) {
    const Eigen::Matrix3f axes =
        Eigen::Quaternionf(Eigen::Vector4f(g(rng), g(rng), g(rng), g(rng)).normalized()).toRotationMatrix();
    const float a = 0.01f, r = std::pow(10.0f, log_ratio(rng));
    const float b = trial % 3 == 0 ? a : a * r;  // λ2 = λ3, or λ1 = λ2 below
    const float c = trial % 3 == 1 ? a * r : b;  // (trial % 3 == 2: all three equal when b = a)
    const Eigen::Vector3f centre(g(rng), g(rng), g(rng));
    std::vector<Eigen::Vector3f> q{centre};
    for (float sign : {1.0f, -1.0f}) {
      q.push_back(centre + sign * a * axes.col(0));
      q.push_back(centre + sign * b * axes.col(1));
      q.push_back(centre + sign * c * axes.col(2));
    }
    const LocalMoments m = MomentsOf(q);
    ASSERT_LE(static_cast<float>(LowestEigenvalueLowerBound(m)), static_cast<float>(LowestEigenvalue(m)))
        << "trial " << trial << " a " << a << " b " << b << " c " << c;
  }
}

TEST(FlattestFirstBound, DegenerateNeighbourhoodsGiveZero) {
  const Eigen::Vector3f p(1.0f, 2.0f, 3.0f);
  EXPECT_EQ(LowestEigenvalueLowerBound(MomentsOf({p, p, p, p})), 0.0);  // duplicates
  const Eigen::Vector3f u(std::nextafter(1.0f, 2.0f), 2.0f, 3.0f);
  EXPECT_EQ(LowestEigenvalueLowerBound(MomentsOf({p, u, p, u, p})), 0.0);  // collinear, one ulp apart
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(LowestEigenvalueLowerBound(MomentsOf({p, Eigen::Vector3f(inf, 0.0f, 0.0f), u})), 0.0);
}

// A noisy box of planes, unorganized, a few NaN points: many tied and near-tied scores.
PointCloud NoisyPlanes(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  PointCloud cloud = PointCloud::Unorganized(0);
  for (int i = 0; i < 6000; ++i) {
    const float x = u(rng), y = u(rng);
    switch (i % 3) {
      case 0:
        cloud.points.emplace_back(x, y, noise(rng));
        break;
      case 1:
        cloud.points.emplace_back(x, noise(rng) + 0.2f * x, y);
        break;
      default:
        cloud.points.emplace_back(std::round(x * 20.0f) / 20.0f, y, 1.0f);
        break;  // duplicates
    }
    if (i % 97 == 0) cloud.points.back().x() = std::numeric_limits<float>::quiet_NaN();
  }
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  return cloud;
}

TEST(FlattestFirstOrder, LazyOrderMakesTheEagerListsCalls) {
  for (std::uint32_t seed : {1u, 2u}) {
    const PointCloud cloud = NoisyPlanes(seed);
    const std::size_t k = 8;
    const auto table = NeighborTable(cloud, k, 0.05f);
    const TableNeighbors neighbors{&table, k};
    const std::vector<std::uint32_t> eager = FlattestFirst(cloud, neighbors);
    ASSERT_GT(eager.size(), 5000u);

    // Everything free: the whole list, in its order.
    std::vector<std::uint32_t> lazy;
    ForEachFlattestFirst(
        cloud, neighbors, [](std::uint32_t) { return true; }, [&](std::uint32_t i) { lazy.push_back(i); });
    EXPECT_EQ(lazy, eager);

    // Each visit takes the point and its neighbours (as a grown region would): the same visits.
    const auto run = [&](auto&& for_each) {
      std::vector<std::uint8_t> taken(cloud.size(), 0);
      std::vector<std::uint32_t> visits;
      for_each([&](std::uint32_t i) { return taken[i] == 0; },
               [&](std::uint32_t i) {
                 visits.push_back(i);
                 taken[i] = 1;
                 neighbors(i, [&](std::uint32_t j) { taken[j] = 1; });
               });
      return visits;
    };
    const auto eager_visits = run([&](auto&& is_free, auto&& visit) {
      for (std::uint32_t i : eager)
        if (is_free(i)) visit(i);
    });
    const auto lazy_visits =
        run([&](auto&& is_free, auto&& visit) { ForEachFlattestFirst(cloud, neighbors, is_free, visit); });
    EXPECT_GT(eager_visits.size(), 100u);
    EXPECT_EQ(lazy_visits, eager_visits);

    // With prefetch hints (what the grower passes): the same visits; each listed point but the
    // first few is hinted once, ahead of its turn.
    std::vector<std::uint32_t> hinted;
    const auto hinted_visits = run([&](auto&& is_free, auto&& visit) {
      ForEachFlattestFirst(cloud, neighbors, is_free, visit, [&](std::uint32_t i) { hinted.push_back(i); });
    });
    EXPECT_EQ(hinted_visits, eager_visits);
    ASSERT_LT(hinted.size(), eager.size());
    EXPECT_GE(hinted.size() + 16, eager.size());
    std::vector<std::uint8_t> listed(cloud.size(), 0), seen(cloud.size(), 0);
    for (std::uint32_t i : eager) listed[i] = 1;
    for (std::uint32_t i : hinted) {
      ASSERT_LT(i, cloud.size());
      EXPECT_TRUE(listed[i]) << "hint for a point not in the list: " << i;
      EXPECT_FALSE(seen[i]) << "second hint for point " << i;
      seen[i] = 1;
    }
  }
}

TEST(FlattestFirstOrder, EmptyAndAllInvalidClouds) {
  PointCloud cloud = PointCloud::Unorganized(0);
  std::vector<std::uint32_t> table;
  const TableNeighbors neighbors{&table, 8};
  int visits = 0;
  ForEachFlattestFirst(
      cloud, neighbors, [](std::uint32_t) { return true; }, [&](std::uint32_t) { ++visits; });
  EXPECT_EQ(visits, 0);
  cloud = PointCloud::Unorganized(10);
  for (auto& p : cloud.points) p.x() = std::numeric_limits<float>::quiet_NaN();
  table = NeighborTable(cloud, 8, 0.05f);
  ForEachFlattestFirst(
      cloud, neighbors, [](std::uint32_t) { return true; }, [&](std::uint32_t) { ++visits; });
  EXPECT_EQ(visits, 0);
}

}  // namespace
}  // namespace facet::detail
