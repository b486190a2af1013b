// 3D binary morphology on bit-packed rows: a kernel offset (dx, dy, dz) is a shift of row
// (y − dy, z − dz) by dx bits; dilation ORs the shifted rows, erosion ANDs them.
#include "facet/voxel/morphology.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace facet::voxel {
namespace {

// out[x] = in[x − s] for every bit x of the row (s < 0 shifts towards lower x); zeros enter.
void ShiftRow(const std::uint64_t* in, std::uint32_t words, int s, std::uint64_t* out) {
  const auto n = static_cast<int>(words);
  const int t = s >= 0 ? s : -s, q = t / 64, r = t % 64;
  for (int w = 0; w < n; ++w) {
    std::uint64_t v = 0;
    if (s >= 0) {
      const int src = w - q;
      if (src >= 0) v = in[src] << r;
      if (r != 0 && src - 1 >= 0) v |= in[src - 1] >> (64 - r);
    } else {
      const int src = w + q;
      if (src < n) v = in[src] >> r;
      if (r != 0 && src + 1 < n) v |= in[src + 1] << (64 - r);
    }
    out[w] = v;
  }
}

// Offsets grouped by (dy, dz), each with its list of dx.
using Groups = std::map<std::pair<int, int>, std::vector<int>>;
Groups GroupOffsets(const KernelConfig& kernel) {
  Groups groups;
  for (const auto& o : KernelOffsets(kernel)) groups[{o[1], o[2]}].push_back(o[0]);
  return groups;
}

BitGrid ApplyGroups(const BitGrid& in, const Groups& groups, bool dilate) {
  BitGrid out(in.origin(), in.nx(), in.ny(), in.nz());
  const std::uint32_t words = in.words_per_row();
  const std::uint64_t last = in.LastWordMask();
  std::vector<std::uint64_t> acc(words), shifted(words);
  const auto ny = static_cast<int>(in.ny()), nz = static_cast<int>(in.nz());
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      std::fill(acc.begin(), acc.end(), dilate ? 0 : ~std::uint64_t{0});
      bool empty = false;
      for (const auto& [dydz, dxs] : groups) {
        // Dilation reads in(p − o), erosion in(p + o).
        const int sy = dilate ? y - dydz.first : y + dydz.first;
        const int sz = dilate ? z - dydz.second : z + dydz.second;
        if (sy < 0 || sz < 0 || sy >= ny || sz >= nz) {
          if (dilate) continue;
          empty = true;  // erosion: a neighbour outside the box is empty
          break;
        }
        const std::uint64_t* src = in.Row(static_cast<std::uint32_t>(sy), static_cast<std::uint32_t>(sz));
        for (int dx : dxs) {
          ShiftRow(src, words, dilate ? dx : -dx, shifted.data());
          for (std::uint32_t w = 0; w < words; ++w)
            acc[w] = dilate ? acc[w] | shifted[w] : acc[w] & shifted[w];
        }
      }
      if (empty) continue;  // the row stays empty
      std::uint64_t* dst = out.Row(static_cast<std::uint32_t>(y), static_cast<std::uint32_t>(z));
      std::copy(acc.begin(), acc.end(), dst);
      dst[words - 1] &= last;
    }
  }
  return out;
}

// Cubes are separable: three passes along x, y and z with a segment of 2r + 1 each (9r ops per
// voxel instead of (2r + 1)³); exact because no pass moves voxels along another pass's axis.
BitGrid Apply(const BitGrid& in, const KernelConfig& kernel, bool dilate) {
  Validate(kernel);
  if (kernel.shape != KernelShape::kCube && kernel.shape != KernelShape::kNeighbourhood26)
    return ApplyGroups(in, GroupOffsets(kernel), dilate);
  const int r = static_cast<int>(kernel.radius);
  Groups along_x, along_y, along_z;
  for (int d = -r; d <= r; ++d) {
    along_x[{0, 0}].push_back(d);
    along_y[{d, 0}].push_back(0);
    along_z[{0, d}].push_back(0);
  }
  return ApplyGroups(ApplyGroups(ApplyGroups(in, along_x, dilate), along_y, dilate), along_z, dilate);
}

}  // namespace

const char* ToString(KernelShape shape) {
  switch (shape) {
    case KernelShape::kNeighbourhood6:
      return "n6";
    case KernelShape::kNeighbourhood18:
      return "n18";
    case KernelShape::kNeighbourhood26:
      return "n26";
    case KernelShape::kCube:
      return "cube";
    case KernelShape::kSphere:
      return "sphere";
  }
  return "unknown";
}

void Validate(const KernelConfig& c) {
  const bool neighbourhood = c.shape == KernelShape::kNeighbourhood6 ||
                             c.shape == KernelShape::kNeighbourhood18 ||
                             c.shape == KernelShape::kNeighbourhood26;
  if (c.radius < 1 || c.radius > 8 || (neighbourhood && c.radius != 1))
    throw std::invalid_argument("KernelConfig.radius = " + std::to_string(c.radius) +
                                " must be in 1..8 (1 for " + ToString(c.shape) + ")");
}

std::vector<std::array<int, 3>> KernelOffsets(const KernelConfig& c) {
  Validate(c);
  const int r = static_cast<int>(c.radius);
  std::vector<std::array<int, 3>> offsets;
  for (int dz = -r; dz <= r; ++dz)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int l1 = std::abs(dx) + std::abs(dy) + std::abs(dz);
        const int l2 = dx * dx + dy * dy + dz * dz;
        bool keep = true;
        if (c.shape == KernelShape::kNeighbourhood6) keep = l1 <= 1;
        if (c.shape == KernelShape::kNeighbourhood18) keep = l1 <= 2;
        if (c.shape == KernelShape::kSphere) keep = l2 <= r * r;
        if (keep) offsets.push_back({dx, dy, dz});
      }
  return offsets;
}

BitGrid Dilate(const BitGrid& grid, const KernelConfig& kernel) { return Apply(grid, kernel, true); }
BitGrid Erode(const BitGrid& grid, const KernelConfig& kernel) { return Apply(grid, kernel, false); }
BitGrid Open(const BitGrid& grid, const KernelConfig& kernel) { return Dilate(Erode(grid, kernel), kernel); }
BitGrid Close(const BitGrid& grid, const KernelConfig& kernel) { return Erode(Dilate(grid, kernel), kernel); }

}  // namespace facet::voxel
