// The cell grower's cell side from the frame (detail/cell_size.hpp): the clean-cell shares against
// a raster pass at the doubled side, the geometric bound, and the side the grower takes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "detail/cell_raster.hpp"
#include "detail/cell_size.hpp"
#include "facet/segmentation/cell_growing.hpp"
#include "synthetic_scene.hpp"

namespace facet {
namespace {

constexpr double kCellSizeHfov = 1.0;

// The clean share straight from a raster pass at `size`: of the cells with a valid pair, those
// with none δ apart (the same expression of the counts as CountCleanCells, so equal bits).
double CleanShareOfRaster(const PointCloud& cloud, std::uint32_t size, float delta) {
  const detail::CellLayout L = detail::CellLayout::Of(cloud.width, cloud.height, size);
  CellGrowWorkspace workspace;
  std::vector<std::uint32_t> labels;
  detail::SumCells(cloud, L, delta * delta, workspace.buffers(), labels);
  std::uint32_t held = 0, spoilt = 0;
  for (const detail::RasterSums& s : workspace.buffers().sums) {
    held += s.inner_pairs > 0 ? 1u : 0u;
    spoilt += s.jumps > 0 ? 1u : 0u;
  }
  return held == 0 ? 1.0 : 1.0 - static_cast<double>(spoilt) / static_cast<double>(held);
}

detail::CleanCellShares SharesAt(const PointCloud& cloud, std::uint32_t size, float delta) {
  const detail::CellLayout L = detail::CellLayout::Of(cloud.width, cloud.height, size);
  CellGrowWorkspace workspace;
  std::vector<std::uint32_t> labels;
  detail::SumCells(cloud, L, delta * delta, workspace.buffers(), labels);
  return detail::CountCleanCells(L, workspace.buffers().sums);
}

TEST(CellSize, CoarseCleanShareEqualsARasterPassAtTwiceTheSide) {
  // Outliers, dropouts and partial cells at the right and bottom of both grids (323×241).
  const auto frame = testing::Render(testing::RoomWithBox(0.65), 323, 241, kCellSizeHfov, RangeNoiseModel::Kinect(), 0.05,
                                     0.05, 7);
  for (std::uint32_t size : {2u, 4u, 8u}) {
    SCOPED_TRACE(::testing::Message() << "side " << size);
    const detail::CleanCellShares c = SharesAt(frame.cloud, size, 0.1f);
    EXPECT_EQ(c.fine, CleanShareOfRaster(frame.cloud, size, 0.1f));
    EXPECT_EQ(c.coarse, CleanShareOfRaster(frame.cloud, 2 * size, 0.1f));
  }
}

TEST(CellSize, CoarsenedSumsEqualARasterPassAtTwiceTheSide) {
  // The same frame as above: partial cells, sub-cells without a valid pixel, several strips.
  const auto frame = testing::Render(testing::RoomWithBox(0.65), 323, 241, kCellSizeHfov, RangeNoiseModel::Kinect(),
                                     0.05, 0.05, 7);
  for (std::uint32_t size : {2u, 4u, 8u}) {
    SCOPED_TRACE(::testing::Message() << "side " << size);
    const detail::CellLayout fine = detail::CellLayout::Of(frame.cloud.width, frame.cloud.height, size);
    const detail::CellLayout twice = detail::CellLayout::Of(frame.cloud.width, frame.cloud.height, 2 * size);
    CellGrowWorkspace a, b;
    std::vector<std::uint32_t> labels;
    detail::SumCells(frame.cloud, fine, 0.01f, a.buffers(), labels);
    detail::SumCells(frame.cloud, twice, 0.01f, b.buffers(), labels);
    std::vector<detail::RasterSums> coarse;
    detail::CoarsenCells(fine, a.buffers().sums, coarse);
    ASSERT_EQ(coarse.size(), twice.count());
    for (std::uint32_t c = 0; c < twice.count(); ++c) {
      const detail::RasterSums &got = coarse[c], &want = b.buffers().sums[c];
      SCOPED_TRACE(::testing::Message() << "cell " << c);
      ASSERT_EQ(got.n, want.n);
      EXPECT_EQ(got.inner_pairs, want.inner_pairs);
      EXPECT_EQ(got.jumps, want.jumps);
      EXPECT_EQ(got.left_pairs, want.left_pairs);
      EXPECT_EQ(got.left_near, want.left_near);
      EXPECT_EQ(got.top_pairs, want.top_pairs);
      EXPECT_EQ(got.top_near, want.top_near);
      // The moments about one reference: got's moved to want's in double, then compared as the
      // raster test compares float sums with double ones (1e-4 of the value, plus 1e-4).
      const Eigen::Vector3d d = got.ref.cast<double>() - want.ref.cast<double>();
      const Eigen::Vector3d sg(got.sx, got.sy, got.sz), sw(want.sx, want.sy, want.sz);
      Eigen::Matrix3d qg, qw;
      qg << got.sxx, got.sxy, got.sxz, got.sxy, got.syy, got.syz, got.sxz, got.syz, got.szz;
      qw << want.sxx, want.sxy, want.sxz, want.sxy, want.syy, want.syz, want.sxz, want.syz, want.szz;
      const double n = got.n;
      const Eigen::Vector3d s_moved = sg + n * d;
      const Eigen::Matrix3d q_moved = qg + d * sg.transpose() + sg * d.transpose() + n * d * d.transpose();
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(s_moved(r), sw(r), 1e-4 * (1.0 + std::abs(sw(r))));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(q_moved(r, k), qw(r, k), 1e-4 * (1.0 + std::abs(qw(r, k))));
      }
    }
  }
}

TEST(CellSize, ScatteredOutliersKeepTheSideEdgesDoubleIt) {
  // A wall filling the view with 1 % outliers (uniform random depths): isolated δ jumps spoil a
  // cell by its area, c(8) = c(4)^4 in expectation (k = 4). The room's edges alone spoil the cells
  // they cross, by their length (k ≈ 2). The room with the outliers is in between, above 3.
  const std::vector<testing::Rect> wall = {{2, 4.0, {-5.0, -5.0}, {5.0, 5.0}}};
  const auto scattered = testing::Render(wall, 176, 144, kCellSizeHfov, RangeNoiseModel::TimeOfFlight(), 0.01, 0.0, 1);
  const auto edges = testing::Render(testing::RoomWithBox(), 176, 144, kCellSizeHfov, RangeNoiseModel::TimeOfFlight(),
                                     0.0, 0.0, 1);
  const auto both = testing::Render(testing::RoomWithBox(), 176, 144, kCellSizeHfov, RangeNoiseModel::TimeOfFlight(),
                                    0.01, 0.0, 1);
  auto exponent = [](const detail::CleanCellShares& c) { return std::log(c.coarse) / std::log(c.fine); };
  const detail::CleanCellShares s = SharesAt(scattered.cloud, 4, 0.1f), e = SharesAt(edges.cloud, 4, 0.1f),
                                b = SharesAt(both.cloud, 4, 0.1f);
  EXPECT_GT(exponent(s), 3.0) << "c(4) " << s.fine << ", c(8) " << s.coarse;
  EXPECT_LT(exponent(e), 3.0) << "c(4) " << e.fine << ", c(8) " << e.coarse;
  EXPECT_GT(exponent(b), 3.0) << "c(4) " << b.fine << ", c(8) " << b.coarse;
  EXPECT_FALSE(detail::CleanSharesAllowDoubling(s));
  EXPECT_TRUE(detail::CleanSharesAllowDoubling(e));
  EXPECT_FALSE(detail::CleanSharesAllowDoubling(b));
  // No jump at all doubles; every fine cell spoilt does not.
  EXPECT_TRUE(detail::CleanSharesAllowDoubling({1.0, 1.0}));
  EXPECT_TRUE(detail::CleanSharesAllowDoubling({1.0, 0.5}));
  EXPECT_FALSE(detail::CleanSharesAllowDoubling({0.0, 0.0}));
}

TEST(CellSize, TheDoubledSideHasAGeometricBound) {
  EXPECT_TRUE(detail::MayDoubleCellSide(176, 144, 100, 4));   // 18 cells of 8 px across
  EXPECT_TRUE(detail::MayDoubleCellSide(361, 181, 100, 4));
  EXPECT_FALSE(detail::MayDoubleCellSide(120, 100, 100, 4));  // 12 cells of 8 px across
  EXPECT_FALSE(detail::MayDoubleCellSide(176, 144, 50, 4));   // 8² > θ
  EXPECT_FALSE(detail::MayDoubleCellSide(640, 480, 100, 8));  // 16 px: above AutoCellSize's 8
  EXPECT_FALSE(detail::MayDoubleCellSide(640, 480, 300, 8));
  EXPECT_TRUE(detail::MayDoubleCellSide(80, 64, 100, 2));     // 2 → 4: 16 cells of 4 px across
}

// The grower's side at grow_cell_size_px = 0, seen through its labels: those of the side forced.
std::vector<std::uint32_t> Labels(const PointCloud& cloud, std::uint32_t size) {
  GrowConfig config;
  config.grow_cells = true;
  config.grow_cell_size_px = size;
  CellGrowWorkspace workspace;
  return GrowRegionsCells(cloud, config, workspace).labels;
}

TEST(CellSize, TheGrowerTakesTheSideTheFrameAllows) {
  const auto edges = testing::Render(testing::RoomWithBox(), 176, 144, kCellSizeHfov, RangeNoiseModel::TimeOfFlight(), 0.0,
                                     0.0, 2);
  const auto outliers = testing::Render(testing::RoomWithBox(), 176, 144, kCellSizeHfov, RangeNoiseModel::TimeOfFlight(),
                                        0.02, 0.01, 2);
  ASSERT_EQ(AutoCellSize(176, 144, 100), 4u);
  EXPECT_EQ(Labels(edges.cloud, 0), Labels(edges.cloud, 8));
  EXPECT_NE(Labels(edges.cloud, 8), Labels(edges.cloud, 4));
  EXPECT_EQ(Labels(outliers.cloud, 0), Labels(outliers.cloud, 4));
  EXPECT_NE(Labels(outliers.cloud, 8), Labels(outliers.cloud, 4));
}

}  // namespace
}  // namespace facet
