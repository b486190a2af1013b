#pragma once
/// \file 3D binary morphology on voxel occupancy (seed 004 §3.7, fig. 6): erosion, dilation,
/// opening and closing with the 6-, 18- and 26-neighbourhoods and with cube and sphere kernels
/// of any radius. Voxels outside the box count as empty, so erosion eats in from the box faces
/// and dilation clips at them (BitGrid::FromKeys adds a margin for that).
#include <array>
#include <cstdint>
#include <vector>

#include "facet/voxel/bit_grid.hpp"

namespace facet::voxel {

enum class KernelShape : std::uint8_t {
  kNeighbourhood6,   ///< centre + face neighbours (|d|₁ <= 1)
  kNeighbourhood18,  ///< + edge neighbours (|d|₁ <= 2 within the 3×3×3 cube)
  kNeighbourhood26,  ///< the full 3×3×3 cube
  kCube,             ///< (2r+1)³ cube
  kSphere,           ///< offsets with |d|₂ <= r
};
const char* ToString(KernelShape shape);

struct KernelConfig {
  KernelShape shape = KernelShape::kNeighbourhood6;
  std::uint32_t radius = 1;  ///< [voxels], 1..8; must be 1 for the 6/18/26-neighbourhoods
};
void Validate(const KernelConfig& config);

/// Offsets (dx, dy, dz) of a symmetric structuring element, the centre included.
std::vector<std::array<int, 3>> KernelOffsets(const KernelConfig& config);

BitGrid Dilate(const BitGrid& grid, const KernelConfig& kernel);
BitGrid Erode(const BitGrid& grid, const KernelConfig& kernel);
/// Erosion then dilation: removes specks smaller than the kernel.
BitGrid Open(const BitGrid& grid, const KernelConfig& kernel);
/// Dilation then erosion: fills gaps and holes smaller than the kernel.
BitGrid Close(const BitGrid& grid, const KernelConfig& kernel);

}  // namespace facet::voxel
