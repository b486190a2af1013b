// search::RadiusGrid against a brute-force oracle: the same keys (squared-distance bits, index) for
// every query, cell size and radius; refusals and bad input.
#include "facet/search/radius_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace facet::search {
namespace {

/// Every valid point within the bound, keyed as RadiusGrid::Within documents, sorted.
std::vector<std::uint64_t> BruteWithin(const PointCloud& c, const Eigen::Vector3f& q, float max_squared) {
  std::vector<std::uint64_t> keys;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c.IsValid(i)) continue;
    const Eigen::Vector3f& p = c.points[i];
    const float dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
    float d2 = dx * dx;  // nanoflann's order: ((dx² + dy²) + dz²)
    d2 += dy * dy;
    d2 += dz * dz;
    if (d2 <= max_squared) keys.push_back((static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(d2)) << 32) | i);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

/// A 1 cm lattice (equal distances everywhere), a dense cluster, a sparse scatter, NaN points and
/// a stack of duplicates.
PointCloud MixedCloud(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> cm(-40, 40);
  std::normal_distribution<float> blob(0.0f, 0.02f);
  std::uniform_real_distribution<float> far(-3.0f, 3.0f);
  PointCloud c;
  for (int i = 0; i < 1500; ++i)
    c.points.emplace_back(0.01f * static_cast<float>(cm(rng)), 0.01f * static_cast<float>(cm(rng)),
                          0.002f * static_cast<float>(cm(rng)));
  for (int i = 0; i < 500; ++i) c.points.emplace_back(1.0f + blob(rng), blob(rng), blob(rng));
  for (int i = 0; i < 200; ++i) c.points.emplace_back(far(rng), far(rng), far(rng));
  for (int i = 0; i < 15; ++i) c.points.push_back(c.points[42]);
  for (std::size_t i = 0; i < c.points.size(); i += 89)
    c.points[i] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  c.points[7] = Eigen::Vector3f(std::numeric_limits<float>::infinity(), 0.0f, 0.0f);
  return c;
}

TEST(RadiusGrid, WithinEqualsBruteForceForEveryCellSizeAndRadius) {
  const PointCloud c = MixedCloud(3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> anywhere(-4.0f, 4.0f);
  std::size_t compared = 0, refused = 0, nonempty = 0;
  for (const double cell : {0.004, 0.03, 0.2, 1.5}) {
    const RadiusGrid grid(c, cell);
    EXPECT_EQ(grid.size(), c.CountValid());
    EXPECT_DOUBLE_EQ(grid.cell_size_m(), cell);
    for (std::size_t i = 0; i < c.size(); i += 13) {
      // Queries at cloud points (ties with the lattice) and anywhere, also outside the cloud's box.
      const Eigen::Vector3f q =
          c.IsValid(i) ? c.points[i] : Eigen::Vector3f(anywhere(rng), anywhere(rng), anywhere(rng));
      for (const float r : {0.0f, 0.01f, 0.035f, 0.1f, 0.6f, 5.0f}) {
        std::vector<std::uint64_t> keys{123u};  // appended to, not replaced
        if (!grid.Within(q, r * r, 10000, keys)) {
          ++refused;
          EXPECT_EQ(keys.size(), 1u);
          continue;
        }
        ASSERT_EQ(keys.front(), 123u);
        keys.erase(keys.begin());
        std::sort(keys.begin(), keys.end());
        ASSERT_EQ(keys, BruteWithin(c, q, r * r)) << "cell " << cell << " point " << i << " radius " << r;
        ++compared;
        nonempty += keys.empty() ? 0 : 1;
      }
    }
  }
  EXPECT_GT(compared, 500u);
  EXPECT_GT(nonempty, 300u);
  EXPECT_GT(refused, 0u);  // 5 m at 4 mm cells: far more rows than allowed
}

TEST(RadiusGrid, RefusesWhatItCannotBoundAndAcceptsTheRest) {
  const PointCloud c = MixedCloud(4);
  const RadiusGrid grid(c, 0.05);
  const Eigen::Vector3f q = c.points[10];
  std::vector<std::uint64_t> keys;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(grid.Within(q, inf, 1000000, keys));
  EXPECT_FALSE(grid.Within(q, nan, 1000000, keys));
  EXPECT_FALSE(grid.Within(q, -1.0f, 1000000, keys));
  EXPECT_FALSE(grid.Within(q, 0.01f, 0, keys));
  EXPECT_FALSE(grid.Within(Eigen::Vector3f(nan, 0.0f, 0.0f), 0.01f, 1000, keys));
  EXPECT_TRUE(keys.empty());
  // A radius of 0.2 cells spans at most two cells per axis: a 2×2 square of rows at most ...
  const Eigen::Vector3f centre(0.025f, 0.025f, 0.025f);
  EXPECT_TRUE(grid.Within(centre, 0.01f * 0.01f, 4, keys));
  // ... a radius of 1.5 cells needs a 4×4 square of rows at least.
  EXPECT_FALSE(grid.Within(centre, 0.075f * 0.075f, 8, keys));
  EXPECT_TRUE(grid.Within(centre, 0.075f * 0.075f, 16, keys));
  std::sort(keys.begin(), keys.end());
  const std::vector<std::uint64_t> all_first = BruteWithin(c, centre, 0.01f * 0.01f);
  std::vector<std::uint64_t> expected = BruteWithin(c, centre, 0.075f * 0.075f);
  expected.insert(expected.end(), all_first.begin(), all_first.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(keys, expected);
  // Far outside the cloud: nothing, and no refusal.
  keys.clear();
  EXPECT_TRUE(grid.Within(Eigen::Vector3f(100.0f, 0.0f, 0.0f), 1.0f, 1, keys));
  EXPECT_TRUE(keys.empty());
}

TEST(RadiusGrid, EmptyCloudsAnswerNothingAndBadCellsThrow) {
  PointCloud empty;
  const RadiusGrid none(empty, 0.1);
  std::vector<std::uint64_t> keys;
  EXPECT_EQ(none.size(), 0u);
  EXPECT_TRUE(none.Within(Eigen::Vector3f::Zero(), 1.0f, 10, keys));
  PointCloud nans;
  nans.points.assign(5, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const RadiusGrid invalid(nans, 0.1);
  EXPECT_TRUE(invalid.Within(Eigen::Vector3f::Zero(), 1.0f, 10, keys));
  EXPECT_TRUE(keys.empty());
  for (const double bad : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(RadiusGrid(nans, bad), std::invalid_argument) << bad;
  PointCloud one;
  one.points.emplace_back(1.0f, 2.0f, 3.0f);
  const RadiusGrid single(one, 0.1);
  EXPECT_TRUE(single.Within(Eigen::Vector3f(1.0f, 2.0f, 3.0f), 0.0f, 10, keys));
  EXPECT_EQ(keys, std::vector<std::uint64_t>{0u});  // itself, at +0
}

}  // namespace
}  // namespace facet::search
