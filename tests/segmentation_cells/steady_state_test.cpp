// The cell grower allocates nothing per frame once its workspace and result have held a frame
// of the size (issue 10): counted through the replaced global operator new of this executable.
#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "facet/segmentation/cell_growing.hpp"
#include "synthetic_scene.hpp"

namespace facet {
namespace {

using testing::RoomWithBox;

TEST(CellGrowSteadyState, NoAllocationOnceTheWorkspaceIsWarm) {
  // Two different Kinect-like frames of one size (outliers, dropouts: non-planar cells, the
  // leftover pixel pass and the merge all run), each segmented once to warm the buffers.
  const auto a = testing::Render(RoomWithBox(0.65), 320, 240, 1.0, RangeNoiseModel::Kinect(), 0.01, 0.02, 2);
  const auto b = testing::Render(RoomWithBox(0.65), 320, 240, 1.0, RangeNoiseModel::Kinect(), 0.02, 0.03, 3);
  GrowConfig config;
  config.grow_cells = true;
  CellGrowWorkspace workspace;
  SegmentationResult result;
  GrowRegionsCells(a.cloud, config, workspace, result);
  const std::vector<std::uint32_t> first = result.labels;
  const std::size_t planes = result.planes.size();
  ASSERT_EQ(result.status, SegmentationStatus::kOk);
  ASSERT_GE(planes, 4u);
  GrowRegionsCells(b.cloud, config, workspace, result);
  const std::size_t before = testing::AllocationCount();
  GrowRegionsCells(a.cloud, config, workspace, result);
  const bool same = result.labels == first && result.planes.size() == planes;  // compared without allocating
  GrowRegionsCells(b.cloud, config, workspace, result);
  const std::size_t after = testing::AllocationCount();
  EXPECT_EQ(after - before, 0u) << "allocations in two warm frames";
  EXPECT_TRUE(same) << "a warm workspace changed the result";
  // The counter counts: a fresh workspace allocates.
  CellGrowWorkspace fresh;
  SegmentationResult other;
  GrowRegionsCells(a.cloud, config, fresh, other);
  EXPECT_GT(testing::AllocationCount(), after);
  EXPECT_EQ(other.labels, first);
}

TEST(CellGrowSteadyState, NoAllocationWhenTheFramesTakeDifferentSides) {
  // 176×144: the room alone takes 8 px cells (edges only), with 2 % outliers it keeps 4 px
  // (cell_size.hpp); the buffers of both sides stay warm across the switch.
  const auto edges = testing::Render(RoomWithBox(), 176, 144, 1.0, RangeNoiseModel::TimeOfFlight(), 0.0, 0.0, 2);
  const auto outliers = testing::Render(RoomWithBox(), 176, 144, 1.0, RangeNoiseModel::TimeOfFlight(), 0.02, 0.01, 2);
  GrowConfig config;
  config.grow_cells = true;
  CellGrowWorkspace workspace;
  SegmentationResult result;
  GrowRegionsCells(edges.cloud, config, workspace, result);
  const std::vector<std::uint32_t> first = result.labels;
  GrowRegionsCells(outliers.cloud, config, workspace, result);
  const std::size_t before = testing::AllocationCount();
  GrowRegionsCells(edges.cloud, config, workspace, result);
  const bool same = result.labels == first;
  GrowRegionsCells(outliers.cloud, config, workspace, result);
  EXPECT_EQ(testing::AllocationCount() - before, 0u) << "allocations in two warm frames";
  EXPECT_TRUE(same) << "a warm workspace changed the result";
}

}  // namespace
}  // namespace facet
