// The exact neighbour index of the scale selection (src/classify/detail/neighbor_search.hpp, nanoflann's tree
// with our result set) against a brute-force oracle, and the scale selection's independence of the query
// order.
#include "../../src/classify/detail/neighbor_search.hpp"
#include "../../src/classify/detail/neighborhood.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "facet/classify/scale_selection.hpp"
#include "facet/search/radius_grid.hpp"
#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

using detail::KeyIndex;
using detail::KeySquared;
using detail::NeighborKey;

/// Every valid point's key, sorted: the oracle's k nearest within the bound are its first ones.
std::vector<NeighborKey> BruteForce(const PointCloud& c, const Eigen::Vector3f& q, std::size_t k,
                                    float bound) {
  std::vector<NeighborKey> all;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c.IsValid(i)) continue;
    const Eigen::Vector3f p = c.points[i];
    const float dx = q.x() - p.x(), dy = q.y() - p.y(), dz = q.z() - p.z();
    float d = dx * dx;
    d += dy * dy;
    d += dz * dz;
    if (d <= bound) all.push_back((static_cast<NeighborKey>(std::bit_cast<std::uint32_t>(d)) << 32) | i);
  }
  std::sort(all.begin(), all.end());
  all.resize(std::min(all.size(), k));
  return all;
}

/// Points on a 1 cm lattice (as Oakland's coordinates), so equal distances are common, some NaN.
PointCloud LatticeCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> cm(-60, 60);
  const auto at = [&](float step) { return step * static_cast<float>(cm(rng)); };
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = at(0.01f), y = at(0.01f), z = at(0.002f);
    c.points.emplace_back(x, y, z);
  }
  for (std::size_t i = 0; i < n; i += 97)
    c.points[i] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  c.points.push_back(c.points[5]);  // a duplicate
  testing::Finish(c);
  return c;
}

TEST(NeighborSearch, NearestEqualsBruteForceWithTiesBoundsAndLargeK) {
  const PointCloud c = LatticeCloud(3000, 7);
  const detail::NeighborSearch index(c);
  EXPECT_EQ(index.size(), c.CountValid());
  // The leaf order names every valid point once.
  std::vector<std::uint32_t> leaf = index.LeafOrder();
  std::sort(leaf.begin(), leaf.end());
  std::vector<std::uint32_t> valid;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.IsValid(i)) valid.push_back(static_cast<std::uint32_t>(i));
  EXPECT_EQ(leaf, valid);
  std::vector<NeighborKey> got;
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t qi = 1; qi < c.size(); qi += 37) {
    const Eigen::Vector3f q = c.IsValid(qi) ? c.points[qi] : Eigen::Vector3f(0.003f, -0.1f, 0.02f);
    for (std::size_t k : {1u, 5u, 16u, 300u, 5000u})
      for (float bound : {inf, 0.0009f, 0.01f, 0.0f}) {
        index.Nearest(q, k, bound, got);
        ASSERT_EQ(got, BruteForce(c, q, k, bound)) << "query " << qi << " k " << k << " bound " << bound;
      }
  }
  // The k nearest are a prefix of the k + 1 nearest, ties included.
  std::vector<NeighborKey> more;
  index.Nearest(c.points[1], 40, inf, more);
  index.Nearest(c.points[1], 39, inf, got);
  EXPECT_TRUE(std::equal(got.begin(), got.end(), more.begin()));
  EXPECT_EQ(KeyIndex(more.front()), 1u);
  EXPECT_EQ(KeySquared(more.front()), 0.0f);
}

TEST(NeighborSearch, EmptyAndBadQueriesGiveNothing) {
  std::vector<NeighborKey> got{1, 2, 3};
  const PointCloud empty;
  detail::NeighborSearch none(empty);
  none.Nearest(Eigen::Vector3f::Zero(), 5, std::numeric_limits<float>::infinity(), got);
  EXPECT_TRUE(got.empty());
  EXPECT_TRUE(none.LeafOrder().empty());
  const PointCloud c = LatticeCloud(200, 3);
  const detail::NeighborSearch index(c);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  index.Nearest(Eigen::Vector3f(nan, 0, 0), 5, 1.0f, got);
  EXPECT_TRUE(got.empty());
  index.Nearest(Eigen::Vector3f::Zero(), 5, nan, got);
  EXPECT_TRUE(got.empty());
  index.Nearest(Eigen::Vector3f::Zero(), 5, -1.0f, got);
  EXPECT_TRUE(got.empty());
  index.Nearest(Eigen::Vector3f::Zero(), 0, 1.0f, got);
  EXPECT_TRUE(got.empty());
}

TEST(SelectScales, ResultsDoNotDependOnTheQueryOrderOrOnTheOtherQueries) {
  // Queries run in the index's leaf order and each first search is bounded by the previous
  // query's: a point's result must still be its own, bit for bit.
  PointCloud c = LatticeCloud(2500, 11);
  testing::AddPlane(c, 30, 0.02, 0.003, 5, Eigen::Vector3f(1.0f, 0.0f, 0.5f));
  testing::AddSphere(c, 400, 0.2, Eigen::Vector3f(-1.5f, 0.0f, 0.0f));
  testing::AddLine(c, 60, 0.01, 0.001, 6, Eigen::Vector3f(0.0f, 1.2f, 0.0f));
  testing::Finish(c);
  ScaleSelectionConfig config;
  config.assumed_range_m = 10.0;
  const ScaleSelectionResult all = SelectScales(c, config);
  std::vector<std::size_t> reversed(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) reversed[i] = c.size() - 1 - i;
  const ScaleSelectionResult back = SelectScales(c, reversed, config);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const PointScale& a = all.points[i];
    const PointScale& b = back.points[c.size() - 1 - i];
    ASSERT_EQ(a.status, b.status) << i;
    ASSERT_EQ(a.k, b.k) << i;
    ASSERT_EQ(a.iterations, b.iterations) << i;
    ASSERT_EQ(a.eigenvalues, b.eigenvalues) << i;
    if (i % 41 == 0) {
      const PointScale one = SelectScales(c, {i}, config).points[0];
      ASSERT_EQ(one.k, a.k) << i;
      ASSERT_EQ(one.eigenvalues, a.eigenvalues) << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 70u);
  EXPECT_GT(all.converged, c.size() / 2);
}

TEST(Neighborhood, GridSearchesGiveTheTreesLists) {
  // The same neighbourhoods with the bounded searches from a search::RadiusGrid (several cell
  // sizes and row limits, so some searches are refused and go to the tree) and from the tree
  // alone: the same counts within every radius, distances and prefix sums.
  const PointCloud c = LatticeCloud(2500, 23);
  const detail::NeighborSearch index(c);
  constexpr std::size_t kCap = 300;
  std::size_t counted = 0;
  for (const double cell : {0.01, 0.04, 0.3}) {
    const search::RadiusGrid grid(c, cell);
    for (const std::size_t rows : {std::size_t{1}, std::size_t{36}, std::size_t{10000}}) {
      detail::Neighborhood tree_only(c, index, kCap), with_grid(c, index, kCap);
      with_grid.UseGrid(&grid, rows);
      for (std::size_t i = 0; i < c.size(); i += 29) {
        if (!c.IsValid(i)) continue;
        tree_only.Reset(c.points[i], 16);
        with_grid.Reset(c.points[i], 16);
        ASSERT_EQ(tree_only.cached(), with_grid.cached()) << i;
        for (const double r : {0.005, 0.02, 0.031, 0.05, 0.08, 0.2, 1e9}) {
          const std::size_t n = tree_only.CountWithin(r);
          ASSERT_EQ(with_grid.CountWithin(r), n) << "point " << i << " radius " << r << " cell " << cell;
          ASSERT_EQ(tree_only.cached(), with_grid.cached()) << i;
          for (std::size_t k = 1; k <= tree_only.cached(); ++k)
            ASSERT_EQ(tree_only.Distance(k), with_grid.Distance(k)) << i << " " << k;
          const std::size_t k = tree_only.cached();
          ASSERT_EQ(tree_only.Sums(k).sum, with_grid.Sums(k).sum) << i;
          ASSERT_EQ(tree_only.Sums(k).zz, with_grid.Sums(k).zz) << i;
          ++counted;
        }
      }
    }
  }
  EXPECT_GT(counted, 3000u);
}

TEST(SelectScales, GridTableRowsGiveTheTreeSearchesResults) {
  // With (nearly) every point queried, the first neighbours come from one grid table
  // (search::KNearestWithinRadius) whose radius is the median k0-th distance: dense points get full
  // rows, some rows hold every point within the radius but fewer than the row's length, the sparse
  // half fall back to the tree. Calls with under half of the points queried use only the tree:
  // the same bits at every point. Ties (a 1 cm lattice, exact duplicates) and NaN points included.
  PointCloud c = LatticeCloud(3000, 13);
  // Sparse: their k0-th neighbours lie beyond the radius.
  testing::AddScatter(c, 300, 3.0, 17, Eigen::Vector3f(-1.5f, -1.5f, -1.5f));
  testing::AddPlane(c, 40, 0.005, 0.001, 19, Eigen::Vector3f(2.0f, 0.0f, 0.0f));  // dense
  for (int i = 0; i < 20; ++i) c.points.push_back(c.points[100]);                 // a stack of duplicates
  testing::Finish(c);
  ScaleSelectionConfig config;
  config.assumed_range_m = 10.0;
  const ScaleSelectionResult table = SelectScales(c, config);
  std::vector<std::vector<std::size_t>> thirds(3);
  for (std::size_t i = 0; i < c.size(); ++i) thirds[i % 3].push_back(i);
  std::size_t compared = 0;
  for (const std::vector<std::size_t>& part : thirds) {
    const ScaleSelectionResult tree = SelectScales(c, part, config);
    for (std::size_t t = 0; t < part.size(); ++t, ++compared) {
      const PointScale& a = table.points[part[t]];
      const PointScale& b = tree.points[t];
      ASSERT_EQ(a.status, b.status) << part[t];
      ASSERT_EQ(a.k, b.k) << part[t];
      ASSERT_EQ(a.iterations, b.iterations) << part[t];
      ASSERT_EQ(a.radius_m, b.radius_m) << part[t];
      ASSERT_EQ(a.eigenvalues, b.eigenvalues) << part[t];
      if (a.normal.allFinite() || b.normal.allFinite()) {
        ASSERT_EQ(a.normal, b.normal) << part[t];
      }
    }
  }
  EXPECT_EQ(compared, c.size());
  EXPECT_GT(table.converged, c.size() / 2);
  EXPECT_GT(table.degenerate, 0u);  // the NaN points at least
}

}  // namespace
}  // namespace facet::classify
