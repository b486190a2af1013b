// Finalize's relabelling (detail/finalize.hpp) against a plain per-label reference: runs of equal
// labels (its eight-at-a-time path), mixed groups, invalid points, dissolved regions and a tail.
#include "detail/finalize.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "detail/region_grower.hpp"

namespace facet {
namespace {

TEST(Finalize, RelabelsRunsAndMixedLabelsAsThePerLabelRule) {
  // Region k (1-based) has k·10 points: with θ = 25 regions 1 and 2 are dissolved; ids by size.
  constexpr std::uint32_t kRegions = 6;
  std::vector<PlaneAccumulator> regions(kRegions);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  for (std::uint32_t k = 0; k < kRegions; ++k)
    for (std::uint32_t n = 0; n < (k + 1) * 10; ++n)
      regions[k].Add({coord(rng), coord(rng), 0.01 * coord(rng)});
  const std::size_t theta = 25;
  PointCloud cloud = PointCloud::Organized(103, 7);  // 721 labels: not a multiple of 8
  for (auto& p : cloud.points) p = Eigen::Vector3f(0.0f, 0.0f, 1.0f);
  std::vector<std::uint32_t> labels(cloud.size());
  for (std::size_t i = 0; i < labels.size();) {  // runs of 1..40 equal labels
    const std::size_t run = 1 + rng() % 40;
    const std::uint32_t r = rng() % (kRegions + 2);
    const std::uint32_t l = r == kRegions + 1 ? detail::kInvalidLabel : r;
    for (std::size_t k = 0; k < run && i < labels.size(); ++k, ++i) labels[i] = l;
  }
  // Expected: new ids by size (largest first), 0 for dissolved regions, kInvalidLabel -> 0.
  std::vector<std::uint32_t> new_id(kRegions + 1, 0);
  for (std::uint32_t k = kRegions; k >= 3; --k) new_id[k] = kRegions - k + 1;
  std::vector<std::uint32_t> want(labels.size());
  std::size_t unexplained = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    want[i] = labels[i] == detail::kInvalidLabel ? 0u : new_id[labels[i]];
    unexplained += labels[i] != detail::kInvalidLabel && want[i] == 0;
  }
  const SegmentationResult r = detail::Finalize(cloud, std::move(labels), regions, {}, theta);
  EXPECT_EQ(r.labels, want);
  EXPECT_EQ(r.unexplained_count, unexplained);
  ASSERT_EQ(r.planes.size(), kRegions - 2);
  for (std::size_t k = 0; k + 1 < r.planes.size(); ++k)
    EXPECT_GT(r.planes[k].point_count, r.planes[k + 1].point_count);
}

}  // namespace
}  // namespace facet
