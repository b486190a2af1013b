#include "facet/search/neighbor_table.hpp"
#include "facet/search/radix_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace facet::search {
namespace {

// Brute-force oracle: row i of the table, computed the same way (float, strict radius, ties by index).
std::vector<std::uint32_t> BruteRow(const PointCloud& cloud, std::size_t i, std::size_t k, float radius) {
  std::vector<std::pair<float, std::uint32_t>> found;
  if (!cloud.IsValid(i)) return std::vector<std::uint32_t>(k, kNoNeighbor);
  const Eigen::Vector3f& p = cloud.points[i];
  for (std::size_t j = 0; j < cloud.size(); ++j) {
    if (j == i || !cloud.IsValid(j)) continue;
    const float dx = cloud.points[j].x() - p.x(), dy = cloud.points[j].y() - p.y(), dz = cloud.points[j].z() - p.z();
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (d2 < radius * radius) found.emplace_back(d2, static_cast<std::uint32_t>(j));
  }
  std::sort(found.begin(), found.end());
  std::vector<std::uint32_t> row(k, kNoNeighbor);
  for (std::size_t t = 0; t < k && t < found.size(); ++t) row[t] = found[t].second;
  return row;
}

void ExpectMatchesBruteForce(const PointCloud& cloud, const NeighborTableConfig& config, const NeighborTable& table) {
  ASSERT_EQ(table.neighbors.size(), cloud.size() * config.k);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::vector<std::uint32_t> expected = BruteRow(cloud, i, config.k, config.radius_m);
    const std::vector<std::uint32_t> got(table.neighbors.begin() + static_cast<std::ptrdiff_t>(i * config.k),
                                         table.neighbors.begin() + static_cast<std::ptrdiff_t>((i + 1) * config.k));
    ASSERT_EQ(got, expected) << "row " << i;
  }
}

TEST(NeighborTable, RandomCloudWithNanMatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  PointCloud cloud = PointCloud::Unorganized(2000);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud.points[i] = Eigen::Vector3f(u(rng), u(rng), u(rng));
    if (i % 17 == 0) cloud.points[i].y() = std::numeric_limits<float>::quiet_NaN();
  }
  for (const std::size_t k : {std::size_t{1}, std::size_t{8}, std::size_t{64}}) {
    NeighborTableConfig config;
    config.k = k;
    config.radius_m = 0.3f;
    ExpectMatchesBruteForce(cloud, config, KNearestWithinRadius(cloud, config));
  }
}

// A dense plane (1 mm spacing, so the grid is much finer than the radius) with sparse outliers
// above it and duplicated points: outliers need the widened search, duplicates tie on distance 0.
TEST(NeighborTable, DensePlaneWithOutliersAndDuplicatesMatchesBruteForce) {
  std::mt19937_64 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.0002f);
  std::uniform_real_distribution<float> u(0.0f, 0.1f);
  PointCloud cloud = PointCloud::Unorganized(0);
  for (int v = 0; v < 64; ++v)
    for (int w = 0; w < 64; ++w)
      cloud.points.emplace_back(0.001f * static_cast<float>(w), 0.001f * static_cast<float>(v), noise(rng));
  for (int o = 0; o < 120; ++o) cloud.points.emplace_back(0.7f * u(rng), 0.7f * u(rng), 0.004f + 0.1f * u(rng));
  for (int d = 0; d < 50; ++d) cloud.points.push_back(cloud.points[static_cast<std::size_t>(d * 61)]);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  NeighborTableConfig config;
  config.radius_m = 0.02f;
  const NeighborTable table = KNearestWithinRadius(cloud, config);
  EXPECT_LT(table.cell_size_m, 0.25f * config.radius_m) << "the grid did not adapt to the density";
  EXPECT_GT(table.widened, 0u) << "the outliers should need a wider search than 3x3x3 cells";
  ExpectMatchesBruteForce(cloud, config, table);
}

// Half the places hold more exact duplicates than k (a scanner's repeated returns), half a single
// point: after a duplicate, the k-th distance and so the next point's distance hint is 0, and a
// single point has nothing at distance 0 (this hung once). Rows must match, ties by index.
TEST(NeighborTable, DuplicatesBeyondKNextToSinglePointsMatchBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  constexpr std::size_t kPlaces = 60, kCopies = 12;
  std::vector<Eigen::Vector3f> points;
  for (std::size_t d = 0; d < kPlaces; ++d) {
    const Eigen::Vector3f p(u(rng), u(rng), u(rng));
    for (std::size_t c = 0; c < (d % 2 == 0 ? kCopies : 1); ++c) points.push_back(p);
  }
  PointCloud cloud = PointCloud::Unorganized(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) cloud.points[i] = points[i];
  NeighborTableConfig config;
  config.k = 8;
  config.radius_m = 0.4f;
  ExpectMatchesBruteForce(cloud, config, KNearestWithinRadius(cloud, config));
}

// Dense blobs (which make the grid fine) among sparse points spread through the volume: most
// sparse points need the widened search, at many ring sizes and in many rows, which walks the
// widened search's row cursors through the whole cell list (k = 3 and 8).
TEST(NeighborTable, SparsePointsAmongDenseBlobsMatchBruteForce) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> blob(0.0f, 0.004f);
  PointCloud cloud = PointCloud::Unorganized(0);
  for (int b = 0; b < 6; ++b) {
    const Eigen::Vector3f centre(u(rng), u(rng), u(rng));
    for (int i = 0; i < 400; ++i)
      cloud.points.push_back(centre + Eigen::Vector3f(blob(rng), blob(rng), blob(rng)));
  }
  for (int i = 0; i < 600; ++i) cloud.points.emplace_back(u(rng), u(rng), u(rng));
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  for (const std::size_t k : {std::size_t{3}, std::size_t{8}}) {
    NeighborTableConfig config;
    config.k = k;
    config.radius_m = 0.15f;
    const NeighborTable table = KNearestWithinRadius(cloud, config);
    EXPECT_GT(table.widened, 300u) << "the sparse points should need the widened search";
    ExpectMatchesBruteForce(cloud, config, table);
  }
}

TEST(NeighborTable, EmptyAllNanAndSinglePointGiveEmptyRows) {
  const NeighborTableConfig config;
  EXPECT_TRUE(KNearestWithinRadius(PointCloud::Unorganized(0), config).neighbors.empty());
  PointCloud nan = PointCloud::Unorganized(5);
  for (auto& p : nan.points) p = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const NeighborTable t = KNearestWithinRadius(nan, config);
  ASSERT_EQ(t.neighbors.size(), 5 * config.k);
  EXPECT_TRUE(std::all_of(t.neighbors.begin(), t.neighbors.end(), [](std::uint32_t j) { return j == kNoNeighbor; }));
  PointCloud one = PointCloud::Unorganized(1);
  one.points[0] = Eigen::Vector3f(1e6f, -1e6f, 3.0f);
  const NeighborTable s = KNearestWithinRadius(one, config);
  EXPECT_TRUE(std::all_of(s.neighbors.begin(), s.neighbors.end(), [](std::uint32_t j) { return j == kNoNeighbor; }));
}

// Points kilometres apart with a tiny radius: the grid caps its cells per axis instead of
// allocating by extent, and the answer stays exact.
TEST(NeighborTable, HugeExtentTinyRadiusStaysExact) {
  PointCloud cloud = PointCloud::Unorganized(0);
  for (int i = 0; i < 40; ++i) {
    const float base = 1000.0f * static_cast<float>(i % 4);
    cloud.points.emplace_back(base + 1e-4f * static_cast<float>(i), -base, 0.5f * base);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  NeighborTableConfig config;
  config.k = 4;
  config.radius_m = 1e-3f;
  ExpectMatchesBruteForce(cloud, config, KNearestWithinRadius(cloud, config));
}

TEST(NeighborTable, BadConfigNamesTheField) {
  const PointCloud cloud = PointCloud::Unorganized(3);
  auto message = [&](NeighborTableConfig c) -> std::string {
    try {
      KNearestWithinRadius(cloud, c);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  NeighborTableConfig c;
  c.k = 0;
  EXPECT_NE(message(c).find("k = 0"), std::string::npos) << message(c);
  c = {};
  c.radius_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(message(c).find("radius_m"), std::string::npos);
  c.radius_m = -1.0f;
  EXPECT_NE(message(c).find("radius_m"), std::string::npos);
  c = {};
  c.cell_occupancy = 0.0;
  EXPECT_NE(message(c).find("cell_occupancy"), std::string::npos);
  c = {};
  c.max_subdivision = 0;
  EXPECT_NE(message(c).find("max_subdivision"), std::string::npos);
}

// Wide and narrow keys with many repeats: the same order as std::stable_sort.
TEST(StableSortByKey, MatchesStableSort) {
  std::mt19937_64 rng(2);
  for (const std::uint64_t range : {std::uint64_t{1}, std::uint64_t{37}, std::uint64_t{1} << 40, ~std::uint64_t{0}}) {
    std::vector<std::uint64_t> keys(5000);
    std::vector<std::uint32_t> values(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
      keys[i] = range == ~std::uint64_t{0} ? rng() : rng() % range;
      values[i] = static_cast<std::uint32_t>(i);
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> expected;
    for (std::size_t i = 0; i < keys.size(); ++i) expected.emplace_back(keys[i], values[i]);
    std::stable_sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    StableSortByKey(keys, values);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      ASSERT_EQ(keys[i], expected[i].first) << i;
      ASSERT_EQ(values[i], expected[i].second) << i;
    }
  }
  std::vector<std::uint64_t> keys(3);
  std::vector<std::uint32_t> values(2);
  EXPECT_THROW(StableSortByKey(keys, values), std::invalid_argument);
}

// The passes cover only the bits below the highest varying one, in digits of equal width: every
// varying width 1..64 (and so every digit width and pass count), under shared high bits, shared
// low bits and both, with repeats; all keys equal and one key leave the order as it is.
TEST(StableSortByKey, MatchesStableSortForEveryVaryingWidth) {
  std::mt19937_64 rng(5);
  for (int bits = 1; bits <= 64; ++bits)
    for (const std::uint64_t high : {std::uint64_t{0}, ~std::uint64_t{0}, std::uint64_t{0x5A5A5A5A5A5A5A5A}})
      for (const int low_shift : {0, 3}) {
        if (bits + low_shift > 64) continue;
        const std::uint64_t span = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
        const std::uint64_t varying = span << low_shift;
        std::vector<std::uint64_t> keys(700);
        std::vector<std::uint32_t> values(keys.size());
        for (std::size_t i = 0; i < keys.size(); ++i) {
          // Few distinct values for some widths (repeats), all of the span for others.
          const std::uint64_t r = bits % 3 == 0 ? rng() % 5 * (span / 4) : rng();
          keys[i] = (high & ~varying) | ((r << low_shift) & varying);
          values[i] = static_cast<std::uint32_t>(keys.size() - i);
        }
        std::vector<std::pair<std::uint64_t, std::uint32_t>> expected;
        for (std::size_t i = 0; i < keys.size(); ++i) expected.emplace_back(keys[i], values[i]);
        std::stable_sort(expected.begin(), expected.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        StableSortByKey(keys, values);
        for (std::size_t i = 0; i < keys.size(); ++i) {
          ASSERT_EQ(keys[i], expected[i].first) << bits << " " << low_shift << " " << i;
          ASSERT_EQ(values[i], expected[i].second) << bits << " " << low_shift << " " << i;
        }
      }
  std::vector<std::uint64_t> same(50, 0xFFFF0000FFFF0000u);
  std::vector<std::uint32_t> values(50);
  for (std::uint32_t i = 0; i < 50; ++i) values[i] = 50 - i;
  const std::vector<std::uint32_t> before = values;
  StableSortByKey(same, values);
  EXPECT_EQ(values, before);
  std::vector<std::uint64_t> one{7};
  std::vector<std::uint32_t> one_value{3};
  StableSortByKey(one, one_value);
  EXPECT_EQ(one[0], 7u);
  EXPECT_EQ(one_value[0], 3u);
}

}  // namespace
}  // namespace facet::search
