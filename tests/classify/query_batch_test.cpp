// The shared candidates of a batch of queries (src/classify/detail/query_batch.hpp) against brute
// force: what a batch claims to hold it holds, and neighbourhoods served from it are the tree's.
#include "../../src/classify/detail/query_batch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "../../src/classify/detail/neighbor_search.hpp"
#include "../../src/classify/detail/neighborhood.hpp"
#include "neighbor_oracle.hpp"
#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

using detail::NeighborKey;

/// Whole-centimetre lattice points (ties everywhere), a dense 1 mm patch, far scatter, a stack of
/// duplicates and NaN points.
PointCloud MixedCloud(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> cm(-40, 40);
  PointCloud c;
  for (int i = 0; i < 3000; ++i)
    c.points.emplace_back(0.01f * static_cast<float>(cm(rng)), 0.01f * static_cast<float>(cm(rng)),
                          0.002f * static_cast<float>(cm(rng)));
  testing::AddPlane(c, 30, 0.001, 0.0002, seed + 1, Eigen::Vector3f(1.0f, 0.0f, 0.0f));
  testing::AddScatter(c, 200, 4.0, seed + 2, Eigen::Vector3f(-2.0f, -2.0f, -2.0f));
  for (int i = 0; i < 25; ++i) c.points.push_back(c.points[7]);
  for (std::size_t i = 0; i < c.points.size(); i += 101)
    c.points[i] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  testing::Finish(c);
  return c;
}

/// The valid points in the tree's leaf order (as SelectScales batches them).
std::vector<std::uint32_t> LeafPoints(const detail::NeighborSearch& index) { return index.LeafOrder(); }

TEST(QueryBatch, HoldsEveryPointWithinItsSafeBoundAndWithinGivesTheirKeys) {
  const PointCloud c = MixedCloud(3);
  const detail::NeighborSearch index(c);
  const std::vector<std::uint32_t> leaf = LeafPoints(index);
  std::size_t checked = 0, unsafe = 0;
  for (const std::size_t candidates :
       {std::size_t{1}, std::size_t{16}, std::size_t{200}, std::size_t{100000}}) {
    for (const std::size_t per_batch : {std::size_t{1}, std::size_t{7}, std::size_t{32}}) {
      detail::QueryBatch batch(c, index, candidates);
      for (std::size_t t = 0; t < leaf.size(); t += per_batch) {
        const std::size_t count = std::min(per_batch, leaf.size() - t);
        batch.Start(leaf.data() + t, count);
        if ((t / per_batch) % 11 != 0) continue;  // skipped batches are not gathered
        for (std::size_t u = t; u < t + count; ++u) {
          // The batch's own queries and points beside them.
          const Eigen::Vector3f own = c.points[leaf[u]];
          const Eigen::Vector3f beside = own + Eigen::Vector3f(0.013f, -0.004f, 0.0f);
          for (const Eigen::Vector3f& q : {own, beside}) {
            const float safe = batch.SafeSquared(q);
            if (!(safe >= 0.0f)) {
              ++unsafe;
              continue;
            }
            if (candidates >= index.size()) {
              EXPECT_EQ(safe, std::numeric_limits<float>::infinity());
            }
            for (const float bound : {0.0f, 1e-4f, 4e-4f, safe, std::numeric_limits<float>::infinity()}) {
              const float b = std::min(bound, safe);
              std::vector<NeighborKey> got(batch.size() + 4);
              const std::size_t reach = batch.Reach(std::sqrt(static_cast<double>(b)), batch.offset_m());
              got.resize(batch.Within(q, b, reach, got.data()));
              std::sort(got.begin(), got.end());
              ASSERT_EQ(got, testing::KeysWithin(c, q, b))
                  << "point " << leaf[u] << " bound " << b << " K " << candidates;
              ++checked;
            }
          }
        }
      }
      EXPECT_GT(batch.gathered(), 0u);
    }
  }
  EXPECT_GT(checked, 2000u);
  EXPECT_GT(unsafe, 0u);  // K = 1: the candidates guarantee nothing beyond the centre
}

TEST(QueryBatch, NeighborhoodsFromABatchAreTheTreesLists) {
  // A detail::Neighborhood answering from batches (some searches refused and sent to the tree)
  // against one with the tree only: the same lists, counts within radii, distances and sums.
  const PointCloud c = MixedCloud(5);
  const detail::NeighborSearch index(c);
  const std::vector<std::uint32_t> leaf = LeafPoints(index);
  constexpr std::size_t kCap = 300;
  std::size_t counted = 0;
  for (const std::size_t candidates : {std::size_t{64}, std::size_t{256}}) {
    detail::QueryBatch batch(c, index, candidates);
    detail::Neighborhood tree_only(c, index, kCap), batched(c, index, kCap);
    batched.UseBatch(&batch);
    constexpr std::size_t kPerBatch = 16;
    for (std::size_t t = 0; t < leaf.size(); ++t) {
      if (t % kPerBatch == 0) batch.Start(leaf.data() + t, std::min(kPerBatch, leaf.size() - t));
      const Eigen::Vector3f q = c.points[leaf[t]];
      tree_only.Reset(q, 16);
      batched.Reset(q, 16);
      ASSERT_EQ(tree_only.cached(), batched.cached()) << t;
      for (const double r : {0.0, 0.005, 0.02, 0.031, 0.05, 0.08, 0.2, 1e9}) {
        ASSERT_EQ(batched.CountWithin(r), tree_only.CountWithin(r)) << "point " << leaf[t] << " radius " << r;
        ASSERT_EQ(tree_only.cached(), batched.cached()) << t;
        for (std::size_t k = 1; k <= tree_only.cached(); ++k)
          ASSERT_EQ(tree_only.Distance(k), batched.Distance(k)) << t << " " << k;
        const std::size_t k = tree_only.cached();
        ASSERT_EQ(tree_only.Sums(k).sum, batched.Sums(k).sum) << t;
        ASSERT_EQ(tree_only.Sums(k).xy, batched.Sums(k).xy) << t;
        ++counted;
      }
      ASSERT_EQ(tree_only.Ensure(120), batched.Ensure(120)) << t;
      ASSERT_EQ(tree_only.Distance(tree_only.cached()), batched.Distance(batched.cached())) << t;
    }
    EXPECT_GT(batch.gathered(), leaf.size() / kPerBatch / 2);
  }
  EXPECT_GT(counted, 40000u);
}

TEST(QueryBatch, WithinEqualsBruteForce) {
  const PointCloud c = MixedCloud(9);
  const detail::NeighborSearch index(c);
  std::vector<NeighborKey> got;
  for (std::size_t i = 0; i < c.size(); i += 37) {
    const Eigen::Vector3f q = c.IsValid(i) ? c.points[i] : Eigen::Vector3f(0.3f, 0.1f, 0.0f);
    for (const float bound : {0.0f, 1e-4f, 9e-4f, 0.04f, 100.0f}) {
      index.Within(q, bound, got);
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, testing::KeysWithin(c, q, bound)) << i << " " << bound;
    }
  }
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  index.Within(nan, 1.0f, got);
  EXPECT_TRUE(got.empty());
  for (const float bad :
       {-1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    index.Within(c.points[1], bad, got);
    EXPECT_TRUE(got.empty()) << bad;
  }
}

TEST(QueryBatch, DegenerateBatchesGuaranteeNothingOrEverything) {
  EXPECT_THROW(
      {
        const PointCloud c = MixedCloud(1);
        const detail::NeighborSearch index(c);
        detail::QueryBatch bad(c, index, 0);
      },
      std::invalid_argument);
  // Empty index: nothing is safe.
  PointCloud empty;
  testing::Finish(empty);
  const detail::NeighborSearch none(empty);
  detail::QueryBatch batch_none(empty, none, 16);
  batch_none.Start(nullptr, 0);
  EXPECT_LT(batch_none.SafeSquared(Eigen::Vector3f::Zero()), 0.0f);
  // Only duplicates: the K nearest of the centre are at distance 0, so nothing is guaranteed.
  PointCloud same;
  for (int i = 0; i < 50; ++i) same.points.emplace_back(1.0f, 2.0f, 3.0f);
  testing::Finish(same);
  const detail::NeighborSearch same_index(same);
  const std::vector<std::uint32_t> leaf = same_index.LeafOrder();
  detail::QueryBatch batch_same(same, same_index, 16);
  batch_same.Start(leaf.data(), 8);
  EXPECT_LT(batch_same.SafeSquared(same.points[0]), 0.0f);
  // Fewer points than candidates: every point is one, for any query; a NaN query is never safe.
  detail::QueryBatch batch_all(same, same_index, 64);
  batch_all.Start(leaf.data(), 8);
  EXPECT_EQ(batch_all.SafeSquared(Eigen::Vector3f(50.0f, 0.0f, 0.0f)),
            std::numeric_limits<float>::infinity());
  EXPECT_EQ(batch_all.size(), 50u);
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_LT(batch_all.SafeSquared(nan), 0.0f);
}

}  // namespace
}  // namespace facet::classify
