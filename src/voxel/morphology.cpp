// 3D binary morphology on bit-packed rows. A structuring element is a set of runs along x, one
// per (dy, dz): offsets dx in [lo, hi]. Each distinct run is applied once per source row (an x
// pass of word shifts), then every output row combines the x-passed rows (y − dy, z − dz) of its
// runs with word-wide OR (dilation) or AND (erosion). The x-passed planes live in a ring of
// 2r + 1 planes per run, so the extra memory is a few planes, and the passes run in place.
#include "facet/voxel/morphology.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace facet::voxel {
namespace {

// out[x] op= in[x − s] for every bit x of the row, |s| < 64 (kernel radii are at most 8); zeros
// enter at the row's ends.
template <bool kOr>
void CombineShifted(const std::uint64_t* in, std::uint32_t words, int s, std::uint64_t* out) {
  auto combine = [out](std::uint32_t w, std::uint64_t v) { out[w] = kOr ? out[w] | v : out[w] & v; };
  if (s == 0) {
    for (std::uint32_t w = 0; w < words; ++w) combine(w, in[w]);
  } else if (s > 0) {
    const int back = 64 - s;
    combine(0, in[0] << s);
    for (std::uint32_t w = 1; w < words; ++w) combine(w, (in[w] << s) | (in[w - 1] >> back));
  } else {
    const int t = -s, back = 64 + s;
    for (std::uint32_t w = 0; w + 1 < words; ++w) combine(w, (in[w] >> t) | (in[w + 1] << back));
    combine(words - 1, in[words - 1] >> t);
  }
}

struct XRun {
  int lo = 0, hi = 0;
  bool operator==(const XRun&) const = default;
};
struct RowRun {
  int dy = 0, dz = 0;
  std::size_t run = 0;  // index into the distinct x runs
};
struct RunKernel {
  std::vector<XRun> runs;  // distinct, the identity run (0, 0) first when present
  std::vector<RowRun> rows;
  int reach_z = 0;  // max |dz|
};

// Offsets (dx, dy, dz) → runs of consecutive dx per (dy, dz).
RunKernel ToRuns(std::vector<std::array<int, 3>> offsets) {
  std::sort(offsets.begin(), offsets.end(), [](const auto& a, const auto& b) {
    return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
  });
  RunKernel k;
  k.runs.push_back({0, 0});
  auto add = [&k](int dy, int dz, XRun run) {
    const auto it = std::find(k.runs.begin(), k.runs.end(), run);
    const auto index = static_cast<std::size_t>(it - k.runs.begin());
    if (it == k.runs.end()) k.runs.push_back(run);
    k.rows.push_back({dy, dz, index});
    k.reach_z = std::max(k.reach_z, std::abs(dz));
  };
  for (std::size_t i = 0; i < offsets.size();) {
    std::size_t j = i + 1;
    while (j < offsets.size() && offsets[j][1] == offsets[i][1] && offsets[j][2] == offsets[i][2] &&
           offsets[j][0] == offsets[j - 1][0] + 1)
      ++j;
    add(offsets[i][1], offsets[i][2], {offsets[i][0], offsets[j - 1][0]});
    i = j;
  }
  return k;
}

// Row `src` combined over the shifts of `run` (dilation reads in(x − dx), erosion in(x + dx)).
void PassX(const std::uint64_t* src, std::uint32_t words, const XRun& run, bool dilate, std::uint64_t* out) {
  if (run.lo == 0 && run.hi == 0) {
    std::copy(src, src + words, out);
    return;
  }
  std::fill(out, out + words, dilate ? 0 : ~std::uint64_t{0});
  for (int dx = run.lo; dx <= run.hi; ++dx) {
    if (dilate)
      CombineShifted<true>(src, words, dx, out);
    else
      CombineShifted<false>(src, words, -dx, out);
  }
}

// In place: every read goes through the ring, which holds the x-passed source planes
// z − reach .. z + reach when output plane z is written, and plane z + reach + 1 is read only
// after it. Writing in place spares a fresh grid per pass: on the VM the benchmarks run on, first
// touching a new 2 MiB grid costs as much as the pass itself (page faults).
void ApplyRuns(BitGrid& grid, const RunKernel& kernel, bool dilate) {
  const std::uint32_t words = grid.words_per_row();
  const std::uint64_t last = grid.LastWordMask();
  const auto ny = static_cast<int>(grid.ny()), nz = static_cast<int>(grid.nz());
  const std::size_t plane = static_cast<std::size_t>(words) * grid.ny();
  const auto slots = static_cast<std::size_t>(2 * kernel.reach_z + 1);
  // ring[run]: slot (sz mod slots) holds plane sz after the x pass of that run.
  std::vector<std::vector<std::uint64_t>> ring(kernel.runs.size(), std::vector<std::uint64_t>(slots * plane));
  std::vector<std::uint64_t> acc(words);
  auto fill_plane = [&](int sz) {
    if (sz < 0 || sz >= nz) return;
    const std::size_t slot = static_cast<std::size_t>(sz) % slots;
    for (std::size_t k = 0; k < ring.size(); ++k)
      for (int y = 0; y < ny; ++y)
        PassX(grid.Row(static_cast<std::uint32_t>(y), static_cast<std::uint32_t>(sz)), words, kernel.runs[k],
              dilate, ring[k].data() + slot * plane + static_cast<std::size_t>(y) * words);
  };
  for (int sz = 0; sz < kernel.reach_z && sz < nz; ++sz) fill_plane(sz);
  for (int z = 0; z < nz; ++z) {
    fill_plane(z + kernel.reach_z);  // the planes z − reach .. z + reach are now in the ring
    for (int y = 0; y < ny; ++y) {
      std::fill(acc.begin(), acc.end(), dilate ? 0 : ~std::uint64_t{0});
      for (const RowRun& r : kernel.rows) {
        const int sy = dilate ? y - r.dy : y + r.dy, sz = dilate ? z - r.dz : z + r.dz;
        if (sy < 0 || sz < 0 || sy >= ny || sz >= nz) {
          if (dilate) continue;
          std::fill(acc.begin(), acc.end(), 0);  // erosion: a neighbour outside the box is empty
          break;
        }
        const std::uint64_t* src = ring[r.run].data() + (static_cast<std::size_t>(sz) % slots) * plane +
                                   static_cast<std::size_t>(sy) * words;
        if (dilate)
          for (std::uint32_t w = 0; w < words; ++w) acc[w] |= src[w];
        else
          for (std::uint32_t w = 0; w < words; ++w) acc[w] &= src[w];
      }
      std::uint64_t* dst = grid.Row(static_cast<std::uint32_t>(y), static_cast<std::uint32_t>(z));
      std::copy(acc.begin(), acc.end(), dst);
      dst[words - 1] &= last;
    }
  }
}

// Cubes are separable: three passes along x, y and z with a segment of 2r + 1 each; exact
// because no pass moves voxels along another pass's axis.
void Apply(BitGrid& grid, const KernelConfig& kernel, bool dilate) {
  Validate(kernel);
  if (kernel.shape != KernelShape::kCube && kernel.shape != KernelShape::kNeighbourhood26) {
    ApplyRuns(grid, ToRuns(KernelOffsets(kernel)), dilate);
    return;
  }
  const int r = static_cast<int>(kernel.radius);
  std::vector<std::array<int, 3>> along_x, along_y, along_z;
  for (int d = -r; d <= r; ++d) {
    along_x.push_back({d, 0, 0});
    along_y.push_back({0, d, 0});
    along_z.push_back({0, 0, d});
  }
  for (const auto& along : {along_x, along_y, along_z}) ApplyRuns(grid, ToRuns(along), dilate);
}

BitGrid Applied(BitGrid grid, const KernelConfig& kernel, std::initializer_list<bool> dilate_steps) {
  for (bool dilate : dilate_steps) Apply(grid, kernel, dilate);
  return grid;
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

BitGrid Dilate(const BitGrid& grid, const KernelConfig& kernel) { return Applied(grid, kernel, {true}); }
BitGrid Erode(const BitGrid& grid, const KernelConfig& kernel) { return Applied(grid, kernel, {false}); }
BitGrid Open(const BitGrid& grid, const KernelConfig& kernel) { return Applied(grid, kernel, {false, true}); }
BitGrid Close(const BitGrid& grid, const KernelConfig& kernel) { return Applied(grid, kernel, {true, false}); }

}  // namespace facet::voxel
