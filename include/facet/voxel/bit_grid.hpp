#pragma once
/// \file A dense occupancy box of voxels, one bit each, x packed into 64-bit words per (y, z)
/// row: the working form of the 3D morphology (a shift along x is a word shift, a shift along y
/// or z picks another row).
#include <cstdint>
#include <vector>

#include "facet/voxel/voxel_grid.hpp"

namespace facet::voxel {

class BitGrid {
 public:
  BitGrid() = default;
  static constexpr std::uint64_t kMaxVoxels = std::uint64_t{1} << 31;  ///< 256 MiB of bits

  /// An empty box of nx × ny × nz voxels whose local (0, 0, 0) is global key `origin`.
  /// std::invalid_argument when a size is 0 or the box exceeds kMaxVoxels.
  BitGrid(const VoxelKey& origin, std::uint32_t nx, std::uint32_t ny, std::uint32_t nz);
  /// The bounding box of `keys` grown by `margin` voxels on every side, with those keys set.
  static BitGrid FromKeys(const std::vector<VoxelKey>& keys, std::uint32_t margin);

  std::uint32_t nx() const { return nx_; }
  std::uint32_t ny() const { return ny_; }
  std::uint32_t nz() const { return nz_; }
  const VoxelKey& origin() const { return origin_; }
  std::uint32_t words_per_row() const { return words_; }

  bool Get(std::int64_t x, std::int64_t y, std::int64_t z) const;  ///< local; false outside
  void Set(std::uint32_t x, std::uint32_t y, std::uint32_t z, bool value = true);
  std::size_t Count() const;
  /// Global keys of the set voxels, sorted by (x, y, z).
  std::vector<VoxelKey> Keys() const;

  std::uint64_t* Row(std::uint32_t y, std::uint32_t z) { return bits_.data() + RowOffset(y, z); }
  const std::uint64_t* Row(std::uint32_t y, std::uint32_t z) const { return bits_.data() + RowOffset(y, z); }
  /// Mask of the valid bits of a row's last word.
  std::uint64_t LastWordMask() const;

 private:
  std::size_t RowOffset(std::uint32_t y, std::uint32_t z) const {
    return (static_cast<std::size_t>(z) * ny_ + y) * words_;
  }
  VoxelKey origin_;
  std::uint32_t nx_ = 0, ny_ = 0, nz_ = 0, words_ = 0;
  std::vector<std::uint64_t> bits_;
};

}  // namespace facet::voxel
