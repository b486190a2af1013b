// Seed 001's grow-largest, seed 003's RANSAC + ICP, and region growing on unorganized clouds.
#include <gtest/gtest.h>

#include "facet/segmentation/grow_largest.hpp"
#include "facet/segmentation/ransac_icp.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "synthetic_scene.hpp"

namespace facet {
namespace {

using testing::BestOverlaps;
using testing::Render;
using testing::RoomWithBox;

testing::SyntheticFrame Room(std::uint64_t seed) {
  return Render(RoomWithBox(), 176, 144, 1.0, RangeNoiseModel::TimeOfFlight(), 0.02, 0.01, seed);
}

void ExpectAllFound(const testing::SyntheticFrame& frame, const SegmentationResult& r, std::size_t min_points,
                    double min_overlap = 0.8) {
  ASSERT_EQ(r.status, SegmentationStatus::kOk) << ToString(r.status);
  const auto overlaps = BestOverlaps(frame.truth, r, min_points);
  ASSERT_FALSE(overlaps.empty());
  for (std::size_t k = 0; k < overlaps.size(); ++k)
    EXPECT_GE(overlaps[k], min_overlap) << "truth plane #" << k;
}

TEST(GrowLargestPlanes, FindsEveryPlaneOfNoisyRoom) {
  const auto frame = Room(11);
  GrowLargestConfig config;
  config.max_failed_rounds = 5;
  const auto r = GrowLargestPlanes(frame.cloud, config);
  ExpectAllFound(frame, r, config.thresholds.theta + 1);
  // The first plane kept is the largest one (the back wall).
  EXPECT_GT(std::abs(r.planes[0].plane.normal.z()), 0.99);
}

TEST(GrowLargestPlanes, DeterministicForAGivenSeed) {
  const auto frame = Room(12);
  GrowLargestConfig config;
  config.seed = 5;
  EXPECT_EQ(GrowLargestPlanes(frame.cloud, config).labels, GrowLargestPlanes(frame.cloud, config).labels);
}

TEST(ExtractPlanesRansacIcp, FindsEveryPlaneOfNoisyRoom) {
  const auto frame = Room(13);
  RansacIcpConfig config;
  config.noise_aware = true;
  const auto r = ExtractPlanesRansacIcp(frame.cloud, config);
  // Unbounded planes take in the other planes' points near them: recall and precision >= 0.7.
  ExpectAllFound(frame, r, 101, 0.7);
  for (const SegmentedPlane& p : r.planes) EXPECT_GT(p.point_count, config.min_points);
}

TEST(ExtractPlanesRansacIcp, RefinedPlaneMatchesTruth) {
  const auto frame = Render(RoomWithBox(), 176, 144, 1.0, RangeNoiseModel{0.002, 0.0, 0.0}, 0.0, 0.0, 14);
  const auto r = ExtractPlanesRansacIcp(frame.cloud, RansacIcpConfig{});
  ASSERT_FALSE(r.planes.empty());
  EXPECT_GT(std::abs(r.planes[0].plane.normal.z()), 0.9999);
  EXPECT_NEAR(r.planes[0].plane.d, 4.0, 0.002);
}

TEST(ExtractPlanesRansacIcp, DeterministicForAGivenSeed) {
  const auto frame = Room(15);
  RansacIcpConfig config;
  config.seed = 9;
  EXPECT_EQ(ExtractPlanesRansacIcp(frame.cloud, config).labels,
            ExtractPlanesRansacIcp(frame.cloud, config).labels);
}

TEST(GrowRegionsUnorganized, FindsEveryPlaneOfShuffledRoom) {
  // The same room as an unorganized cloud in shuffled order: neighbours come from the kd-tree.
  const auto frame = Room(16);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < frame.cloud.size(); ++i)
    if (frame.cloud.IsValid(i)) order.push_back(i);
  std::mt19937_64 rng(3);
  std::shuffle(order.begin(), order.end(), rng);
  testing::SyntheticFrame shuffled;
  shuffled.cloud = frame.cloud.Select(order);
  for (std::size_t i : order) shuffled.truth.push_back(frame.truth[i]);
  GrowConfig config;
  config.thresholds.noise_aware = true;
  const auto r = GrowRegionsUnorganized(shuffled.cloud, config);
  ExpectAllFound(shuffled, r, config.thresholds.theta + 1);
  // The organized entry point hands unorganized clouds over.
  EXPECT_EQ(GrowRegionsOrganized(shuffled.cloud, config).labels, r.labels);
}

}  // namespace
}  // namespace facet
