// Finalize's relabelling (detail/finalize.hpp) against a plain per-label reference: runs of equal
// labels (its eight-at-a-time path), mixed groups, invalid points, dissolved regions and a tail;
// and labels read through a region list (the cell grower's leftover merge) against relabelling first.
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

TEST(Finalize, LabelsReadThroughARegionListAsIfRelabelledFirst) {
  // Eight labels name five regions (labels 2 and 7 were merged into region 1, 5 into region 3):
  // the result must equal Finalize of the relabelled image, byte for byte.
  const std::vector<std::uint32_t> label_regions = {1, 1, 2, 3, 3, 4, 1, 5};
  std::vector<PlaneAccumulator> regions(5);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  const std::uint32_t sizes[5] = {90, 12, 60, 60, 40};  // region 2 is dissolved at θ = 25; 3 and 4 tie
  for (std::uint32_t k = 0; k < 5; ++k)
    for (std::uint32_t n = 0; n < sizes[k]; ++n) regions[k].Add({coord(rng), coord(rng), 0.01 * coord(rng)});
  PointCloud cloud = PointCloud::Organized(61, 5);
  for (auto& p : cloud.points) p = Eigen::Vector3f(0.0f, 0.0f, 1.0f);
  std::vector<std::uint32_t> labels(cloud.size());
  for (std::size_t i = 0; i < labels.size();) {
    const std::size_t run = 1 + rng() % 20;
    const auto r = static_cast<std::uint32_t>(rng() % 10);  // 0 free, 1..8 labels, 9 invalid
    const std::uint32_t l = r == 9 ? detail::kInvalidLabel : r;
    for (std::size_t k = 0; k < run && i < labels.size(); ++k, ++i) labels[i] = l;
  }
  std::vector<std::uint32_t> relabelled = labels;
  for (auto& l : relabelled)
    if (l != 0 && l != detail::kInvalidLabel) l = label_regions[l - 1];
  std::vector<SharedPoint> shared = {{3, 7}, {4, 2}}, shared_relabelled = {{3, 1}, {4, 1}};
  const SegmentationResult want = detail::Finalize(cloud, std::move(relabelled), regions, std::move(shared_relabelled), 25);
  detail::FinalizeScratch scratch;
  SegmentationResult got;
  detail::Finalize(cloud, std::move(labels), regions, std::move(shared), 25, scratch, got, &label_regions);
  EXPECT_EQ(got.labels, want.labels);
  EXPECT_EQ(got.unexplained_count, want.unexplained_count);
  ASSERT_EQ(got.planes.size(), want.planes.size());
  ASSERT_EQ(got.planes.size(), 4u);
  for (std::size_t k = 0; k < got.planes.size(); ++k) EXPECT_EQ(got.planes[k].point_count, want.planes[k].point_count);
  ASSERT_EQ(got.shared.size(), want.shared.size());
  for (std::size_t k = 0; k < got.shared.size(); ++k) EXPECT_EQ(got.shared[k].plane_id, want.shared[k].plane_id);
}

}  // namespace
}  // namespace facet
