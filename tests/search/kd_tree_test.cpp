#include "facet/search/kd_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace facet::search {
namespace {

PointCloud RandomCloud(std::size_t n, std::uint64_t seed, double nan_fraction) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  PointCloud cloud = PointCloud::Unorganized(n);
  for (auto& p : cloud.points) {
    p = Eigen::Vector3f(u(rng), u(rng), u(rng));
    if (coin(rng) < nan_fraction) p.x() = std::numeric_limits<float>::quiet_NaN();
  }
  return cloud;
}

// Brute-force oracle: squared distances of every valid point, sorted.
std::vector<float> BruteDistances(const PointCloud& cloud, const Eigen::Vector3f& q) {
  std::vector<float> d;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.IsValid(i)) d.push_back((cloud.points[i] - q).squaredNorm());
  std::sort(d.begin(), d.end());
  return d;
}

TEST(KdTree, NearestMatchesBruteForce) {
  const PointCloud cloud = RandomCloud(2000, 7, 0.1);
  const KdTree tree(cloud);
  EXPECT_EQ(tree.size(), cloud.CountValid());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-1.2f, 1.2f);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    const std::vector<float> oracle = BruteDistances(cloud, q);
    for (std::size_t k : {std::size_t{1}, std::size_t{8}, std::size_t{100}}) {
      const auto nn = tree.Nearest(q, k);
      ASSERT_EQ(nn.size(), k);
      for (std::size_t i = 0; i < k; ++i) {
        EXPECT_NEAR(nn[i].squared_distance, oracle[i], 1e-6f) << "k=" << k << " rank " << i;
        ASSERT_TRUE(cloud.IsValid(nn[i].index)) << "returned an invalid point";
        EXPECT_NEAR((cloud.points[nn[i].index] - q).squaredNorm(), nn[i].squared_distance, 1e-6f)
            << "index does not name the original cloud point";
      }
    }
  }
}

TEST(KdTree, NearestWithinIsTheNearestBelowTheBound) {
  const PointCloud cloud = RandomCloud(2000, 13, 0.1);
  const KdTree tree(cloud);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    const float nearest = BruteDistances(cloud, q).front();
    const auto nn = tree.Nearest(q, 1);
    ASSERT_EQ(nn.size(), 1u);
    Neighbor within;
    // Above the nearest distance: the same point as Nearest(q, 1).
    ASSERT_TRUE(tree.NearestWithin(q, 1.01f * nearest + 1e-6f, within)) << "trial " << trial;
    EXPECT_EQ(within.index, nn[0].index);
    EXPECT_EQ(within.squared_distance, nn[0].squared_distance);
    // A bound equal to the nearest squared distance keeps it (<=); below it, nothing.
    ASSERT_TRUE(tree.NearestWithin(q, nn[0].squared_distance, within));
    EXPECT_EQ(within.index, nn[0].index);
    EXPECT_FALSE(tree.NearestWithin(q, 0.99f * nearest - 1e-6f, within)) << "trial " << trial;
  }
  Neighbor out;
  EXPECT_FALSE(tree.NearestWithin(Eigen::Vector3f(0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN()), 1.0f, out));
  EXPECT_FALSE(tree.NearestWithin(Eigen::Vector3f::Zero(), -1.0f, out));
  EXPECT_FALSE(tree.NearestWithin(Eigen::Vector3f::Zero(), std::numeric_limits<float>::quiet_NaN(), out));
  EXPECT_TRUE(tree.NearestWithin(Eigen::Vector3f::Zero(), std::numeric_limits<float>::infinity(), out));
  const KdTree empty(PointCloud{});
  EXPECT_FALSE(empty.NearestWithin(Eigen::Vector3f::Zero(), 1.0f, out));
}

TEST(KdTree, RadiusMatchesBruteForce) {
  const PointCloud cloud = RandomCloud(3000, 11, 0.05);
  const KdTree tree(cloud);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    const float r = 0.05f + 0.004f * static_cast<float>(trial);
    const std::vector<float> all = BruteDistances(cloud, q);
    const auto expected =
        static_cast<std::size_t>(std::upper_bound(all.begin(), all.end(), r * r) - all.begin());
    const auto found = tree.Radius(q, r);
    ASSERT_EQ(found.size(), expected) << "radius " << r;
    for (std::size_t i = 0; i < found.size(); ++i) {
      EXPECT_LE(found[i].squared_distance, r * r * (1 + 1e-6f));
      if (i > 0) {
        EXPECT_LE(found[i - 1].squared_distance, found[i].squared_distance) << "not sorted";
      }
    }
  }
}

TEST(KdTree, SelfIsNearestAndKLargerThanCloud) {
  const PointCloud cloud = RandomCloud(20, 1, 0.0);
  const KdTree tree(cloud);
  const auto nn = tree.Nearest(cloud.points[4], 100);
  ASSERT_EQ(nn.size(), 20u);
  EXPECT_EQ(nn[0].index, 4u);
  EXPECT_EQ(nn[0].squared_distance, 0.0f);
}

TEST(KdTree, EmptyAndAllNanCloudsAreNotErrors) {
  const KdTree empty(PointCloud{});
  EXPECT_TRUE(empty.empty());
  EXPECT_TRUE(empty.Nearest({0, 0, 0}, 5).empty());
  EXPECT_TRUE(empty.Radius({0, 0, 0}, 1.0f).empty());
  const KdTree nans(PointCloud::Organized(4, 3));
  EXPECT_EQ(nans.size(), 0u);
  EXPECT_TRUE(nans.Nearest({0, 0, 0}, 5).empty());
}

TEST(KdTree, BadQueriesReturnNothing) {
  const PointCloud cloud = RandomCloud(50, 2, 0.0);
  const KdTree tree(cloud);
  EXPECT_TRUE(tree.Nearest({0, 0, 0}, 0).empty());
  EXPECT_TRUE(tree.Radius({0, 0, 0}, -1.0f).empty());
  EXPECT_TRUE(tree.Radius({0, 0, 0}, std::numeric_limits<float>::quiet_NaN()).empty());
  EXPECT_TRUE(tree.Nearest({std::numeric_limits<float>::quiet_NaN(), 0, 0}, 3).empty());
}

TEST(KdTree, ValidateNamesField) {
  try {
    Validate(KdTreeConfig{0});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaf_size"), std::string::npos);
  }
}

}  // namespace
}  // namespace facet::search
