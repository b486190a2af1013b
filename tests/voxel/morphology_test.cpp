// 3D morphology against a brute-force oracle on random grids, for every kernel of seed 004 fig. 6.
#include "facet/voxel/morphology.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace facet::voxel {
namespace {

std::set<VoxelKey> Oracle(const BitGrid& g, const KernelConfig& kernel, bool dilate) {
  const auto offsets = KernelOffsets(kernel);
  std::set<VoxelKey> out;
  for (std::uint32_t z = 0; z < g.nz(); ++z)
    for (std::uint32_t y = 0; y < g.ny(); ++y)
      for (std::uint32_t x = 0; x < g.nx(); ++x) {
        bool any = false, all = true;
        for (const auto& o : offsets) {
          const bool v = g.Get(std::int64_t{x} + o[0], std::int64_t{y} + o[1], std::int64_t{z} + o[2]);
          any |= v;
          all &= v;
        }
        if (dilate ? any : all)
          out.insert({g.origin().x + static_cast<std::int32_t>(x),
                      g.origin().y + static_cast<std::int32_t>(y),
                      g.origin().z + static_cast<std::int32_t>(z)});
      }
  return out;
}

TEST(Morphology, KernelSizesMatchFigure6) {
  EXPECT_EQ(KernelOffsets({KernelShape::kNeighbourhood6, 1}).size(), 7u);
  EXPECT_EQ(KernelOffsets({KernelShape::kNeighbourhood18, 1}).size(), 19u);
  EXPECT_EQ(KernelOffsets({KernelShape::kNeighbourhood26, 1}).size(), 27u);
  EXPECT_EQ(KernelOffsets({KernelShape::kCube, 2}).size(), 125u);
  EXPECT_EQ(KernelOffsets({KernelShape::kSphere, 2}).size(), 33u);
  EXPECT_THROW(KernelOffsets({KernelShape::kNeighbourhood6, 2}), std::invalid_argument);
  EXPECT_THROW(KernelOffsets({KernelShape::kSphere, 0}), std::invalid_argument);
}

TEST(Morphology, DilationAndErosionEqualTheBruteForceOracle) {
  std::mt19937_64 rng(7);
  std::bernoulli_distribution fill(0.3);
  // 70 columns: the rows span two words, so shifts cross a word boundary.
  // 10 × 10 in y and z: the sphere of radius 3 still leaves something of the dense block.
  BitGrid g({-5, 3, -2}, 70, 10, 10);
  for (std::uint32_t z = 0; z < 10; ++z)
    for (std::uint32_t y = 0; y < 10; ++y)
      for (std::uint32_t x = 0; x < 70; ++x)
        if (fill(rng)) g.Set(x, y, z);
  BitGrid dense = g;  // erosion needs solid parts to leave anything
  for (std::uint32_t z = 1; z < 9; ++z)
    for (std::uint32_t y = 1; y < 9; ++y)
      for (std::uint32_t x = 30; x < 68; ++x) dense.Set(x, y, z);
  for (const KernelConfig k :
       {KernelConfig{KernelShape::kNeighbourhood6, 1}, KernelConfig{KernelShape::kNeighbourhood18, 1},
        KernelConfig{KernelShape::kNeighbourhood26, 1}, KernelConfig{KernelShape::kCube, 2},
        KernelConfig{KernelShape::kSphere, 2}, KernelConfig{KernelShape::kSphere, 3}}) {
    SCOPED_TRACE(ToString(k.shape));
    const auto dilated = Dilate(g, k).Keys();
    EXPECT_EQ(std::set<VoxelKey>(dilated.begin(), dilated.end()), Oracle(g, k, true));
    const auto eroded = Erode(dense, k).Keys();
    const auto oracle = Oracle(dense, k, false);
    EXPECT_FALSE(oracle.empty());
    EXPECT_EQ(std::set<VoxelKey>(eroded.begin(), eroded.end()), oracle);
  }
}

TEST(Morphology, OpeningRemovesSpecksAndClosingFillsHoles) {
  std::vector<VoxelKey> block;
  for (int x = 0; x < 6; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 0; z < 6; ++z)
        if (!(x == 2 && y == 3 && z == 3)) block.push_back({x, y, z});  // a one-voxel hole
  block.push_back({12, 12, 12});                                        // a lone speck
  const BitGrid g = BitGrid::FromKeys(block, 2);
  const KernelConfig k6{KernelShape::kNeighbourhood6, 1};
  const BitGrid opened = Open(g, k6);
  EXPECT_FALSE(opened.Get(12 - g.origin().x, 12 - g.origin().y, 12 - g.origin().z));
  const BitGrid closed = Close(g, k6);
  EXPECT_TRUE(closed.Get(2 - g.origin().x, 3 - g.origin().y, 3 - g.origin().z));
  EXPECT_EQ(closed.Count(), g.Count() + 1);  // only the hole is added: a box is closed under n6
  // Idempotence: opening and closing twice change nothing more.
  EXPECT_EQ(Open(opened, k6).Keys(), opened.Keys());
  EXPECT_EQ(Close(closed, k6).Keys(), closed.Keys());
}

TEST(BitGrid, KeysRoundTripAndBadSizesThrow) {
  const std::vector<VoxelKey> keys{{-3, 0, 1}, {60, 2, -4}, {64, 2, -4}};
  EXPECT_EQ(BitGrid::FromKeys(keys, 1).Keys(), keys);
  EXPECT_EQ(BitGrid::FromKeys({}, 1).Count(), 0u);
  EXPECT_THROW(BitGrid({0, 0, 0}, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(BitGrid({0, 0, 0}, 1u << 11, 1u << 10, 1u << 11), std::invalid_argument);  // 2^32 voxels
}

}  // namespace
}  // namespace facet::voxel
