// Dense bit-packed occupancy boxes.
#include "facet/voxel/bit_grid.hpp"

#include <algorithm>
#include <bit>
#include <limits>
#include <stdexcept>
#include <string>

namespace facet::voxel {

BitGrid::BitGrid(const VoxelKey& origin, std::uint32_t nx, std::uint32_t ny, std::uint32_t nz)
    : origin_(origin), nx_(nx), ny_(ny), nz_(nz), words_((nx + 63) / 64) {
  if (nx == 0 || ny == 0 || nz == 0 || static_cast<double>(nx) * ny * nz > static_cast<double>(kMaxVoxels))
    throw std::invalid_argument("BitGrid: size " + std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                                std::to_string(nz) + " must be non-empty and at most 2^31 voxels");
  bits_.assign(static_cast<std::size_t>(words_) * ny * nz, 0);
}

BitGrid BitGrid::FromKeys(const std::vector<VoxelKey>& keys, std::uint32_t margin) {
  if (keys.empty()) return BitGrid({0, 0, 0}, 1, 1, 1);
  std::array<std::int64_t, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<std::int64_t>::max());
  hi.fill(std::numeric_limits<std::int64_t>::min());
  for (const VoxelKey& k : keys) {
    const std::array<std::int64_t, 3> c{k.x, k.y, k.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  auto extent = [&](int a) {
    return static_cast<std::uint32_t>(hi[a] - lo[a] + 1 + 2 * std::int64_t{margin});
  };
  const VoxelKey origin{static_cast<std::int32_t>(lo[0] - margin), static_cast<std::int32_t>(lo[1] - margin),
                        static_cast<std::int32_t>(lo[2] - margin)};
  BitGrid grid(origin, extent(0), extent(1), extent(2));
  for (const VoxelKey& k : keys)
    grid.Set(static_cast<std::uint32_t>(k.x - origin.x), static_cast<std::uint32_t>(k.y - origin.y),
             static_cast<std::uint32_t>(k.z - origin.z));
  return grid;
}

bool BitGrid::Get(std::int64_t x, std::int64_t y, std::int64_t z) const {
  if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_) return false;
  const std::uint64_t* row = Row(static_cast<std::uint32_t>(y), static_cast<std::uint32_t>(z));
  return (row[x >> 6] >> (x & 63)) & 1u;
}

void BitGrid::Set(std::uint32_t x, std::uint32_t y, std::uint32_t z, bool value) {
  if (x >= nx_ || y >= ny_ || z >= nz_) throw std::out_of_range("BitGrid::Set outside the box");
  std::uint64_t& word = Row(y, z)[x >> 6];
  const std::uint64_t bit = std::uint64_t{1} << (x & 63);
  word = value ? (word | bit) : (word & ~bit);
}

std::uint64_t BitGrid::LastWordMask() const {
  const std::uint32_t used = nx_ - 64 * (words_ - 1);
  return used == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << used) - 1;
}

std::size_t BitGrid::Count() const {
  std::size_t n = 0;
  for (std::uint64_t w : bits_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

std::vector<VoxelKey> BitGrid::Keys() const {
  std::vector<VoxelKey> keys;
  keys.reserve(Count());
  for (std::uint32_t z = 0; z < nz_; ++z)
    for (std::uint32_t y = 0; y < ny_; ++y) {
      const std::uint64_t* row = Row(y, z);
      for (std::uint32_t w = 0; w < words_; ++w)
        for (std::uint64_t bits = row[w]; bits != 0; bits &= bits - 1) {
          const auto x =
              static_cast<std::int32_t>(64 * w + static_cast<std::uint32_t>(std::countr_zero(bits)));
          keys.push_back({origin_.x + x, origin_.y + static_cast<std::int32_t>(y),
                          origin_.z + static_cast<std::int32_t>(z)});
        }
    }
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace facet::voxel
