// The search of one point over its cell's 3×3×3 block of the sorted grid, and the widened search
// when that block cannot settle the answer (neighbor_table.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sorted_grid.hpp"
#include "facet/search/sort_network.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace facet::search::detail {

/// One cell's 3×3×3 block: nine ranges of the sorted points (one per row of three cells), and
/// the scratch of the per-point search over them (reused: no allocation per point). Survivors
/// are collected first and sorted once: inserting each into the top-k as it comes cost ~2× more
/// (block order is no distance order, so most insertions shift).
class Block {
 public:
  void Gather(const SortedGrid&, const std::array<std::uint32_t, 9>& begin,
              const std::array<std::uint32_t, 9>& end) {
    begin_ = begin, end_ = end;
    size_ = 0;
    for (std::size_t r = 0; r < 9; ++r) size_ += end[r] - begin[r];
    if (keys_.size() < 2 * size_) keys_.resize(4 * size_);  // survivors, and room for a second list
    // The block as one list of four-point groups (start, lanes within the row), shared by the
    // cell's points: one loop per point instead of nine, whose varying ends mispredicted.
    if (group_start_.size() < size_ + 9) group_start_.resize(2 * size_ + 9), group_lanes_.resize(2 * size_ + 9);
    groups_ = 0;
    for (std::size_t r = 0; r < 9; ++r)
      for (std::uint32_t j = begin[r]; j < end[r]; j += 4, ++groups_) {
        group_start_[groups_] = j;
        group_lanes_[groups_] = (1u << std::min(end[r] - j, 4u)) - 1u;
      }
  }
  std::size_t size() const { return size_; }

  /// The k nearest of the block to sorted point `self` strictly within the radius (`below_r2`:
  /// the largest float below r², an inclusive limit). `hint`: a guess of the k-th squared
  /// distance; candidates beyond it are skipped unless fewer than k are within it (then the limit
  /// doubles and the block is scanned again), so the answer does not depend on the guess. Ties by
  /// index: the survivors are ordered by (squared distance bits, index) packed in one 64-bit key.
  void Search(const SortedGrid& grid, std::uint32_t self, float below_r2, float hint, TopK& best) {
    const std::size_t want = best.capacity();
    // The limit at least doubles from a floor of 1e-4·r², so the loop ends within 14 rounds even
    // when the hint is 0 (the previous point had k exact duplicates).
    const float floor = 1e-4f * below_r2;
    float limit = std::min(std::max(hint, floor), below_r2);
    std::size_t n = Survivors(grid, self, limit);
    while (n < want && limit != below_r2) {
      limit = std::min(2.0f * limit, below_r2);
      n = Survivors(grid, self, limit);
    }
    std::uint64_t* keys = keys_.data();
    const std::size_t take = std::min(want, n);
    if (n > 16 && take <= 12) {
      // Too many for the networks: keep those within a smaller limit, aimed at 12 points (a count
      // grows as the limit^(3/2) in a volume, ^1 on a surface, where this keeps ~n^(1/3)·5.2 >= 13),
      // without branches; if it still keeps at least k and at most 16 they hold the k nearest.
      const float smaller = limit * std::cbrt((12.0f / static_cast<float>(n)) * (12.0f / static_cast<float>(n)));
      const std::uint64_t bound = static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(smaller)) << 32 | 0xFFFFFFFFu;
      std::size_t m = 0;
      for (std::size_t t = 0; t < n; ++t) {
        const std::uint64_t key = keys[t];
        keys_[n + m] = key;
        m += static_cast<std::size_t>(key <= bound);
      }
      if (m >= take && m <= 16) {
        std::copy_n(keys + n, m, keys);
        n = m;
      }
    }
    if (n <= 8) {
      SortNetwork<8>(keys, n);
    } else if (n <= 16) {
      SortNetwork<16>(keys, n);
    } else {
      if (take < n) std::nth_element(keys, keys + take, keys + n);
      if (take <= 8)
        SortNetwork<8>(keys, take);
      else if (take <= 16)
        SortNetwork<16>(keys, take);
      else
        std::sort(keys, keys + take);
    }
    best.Assign(keys, take);
  }

 private:
  /// keys_ of the block points other than `self` with squared distance <= limit (in block
  /// order); returns their number.
  std::size_t Survivors(const SortedGrid& grid, std::uint32_t self, float limit) {
    const float px = grid.x[self], py = grid.y[self], pz = grid.z[self];
    const float *xs = grid.x.data(), *ys = grid.y.data(), *zs = grid.z.data();
    const std::uint32_t* original = grid.original.data();
    std::uint64_t* keys = keys_.data();
    std::size_t n = 0;
#if defined(__SSE2__)
    // Four at a time (the sorted arrays are padded by SortedGrid::kPad, the lanes past a row's end
    // masked off): the same operations as the scalar loop ((dx² + dy²) + dz², no fused
    // multiply-add), so the same bits as the brute-force oracle.
    const __m128 vx = _mm_set1_ps(px), vy = _mm_set1_ps(py), vz = _mm_set1_ps(pz), vl = _mm_set1_ps(limit);
    const std::uint32_t* starts = group_start_.data();
    const std::uint32_t* lanes = group_lanes_.data();
    for (std::size_t g = 0; g < groups_; ++g) {
      {
        const std::uint32_t j = starts[g];
        const __m128 dx = _mm_sub_ps(_mm_loadu_ps(xs + j), vx);
        const __m128 dy = _mm_sub_ps(_mm_loadu_ps(ys + j), vy);
        const __m128 dz = _mm_sub_ps(_mm_loadu_ps(zs + j), vz);
        const __m128 d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
        // The lanes past the row's end and self's lane off, without branches (row lengths vary;
        // a branch on them mispredicted).
        const std::uint32_t rel = self - j;  // self's lane if < 4
        const auto mask = static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(d, vl))) & lanes[g] &
                          ~(static_cast<unsigned>(rel < 4u) << (rel & 3u));
        if (mask == 0) continue;
        // Most candidates are beyond the limit, so groups without survivors are skipped; in the
        // others all four packed keys (distance bits above the cloud index, as TopK::Pack) are
        // stored and the count advances by the kept lanes, with no loop over the lanes.
        StoreKeptKeys(_mm_loadu_si128(reinterpret_cast<const __m128i*>(original + j)), d, mask, keys, n);
      }
    }
#else
    auto keep = [&](std::uint32_t j, float d2) {
      keys[n] = TopK::Pack(d2, original[j]);
      n += static_cast<std::size_t>(j != self);
    };
    for (std::size_t r = 0; r < 9; ++r)
      for (std::uint32_t j = begin_[r]; j < end_[r]; ++j) {
        const float dx = xs[j] - px, dy = ys[j] - py, dz = zs[j] - pz;
        const float d2 = dx * dx + dy * dy + dz * dz;
        if (d2 <= limit) keep(j, d2);
      }
#endif
    return n;
  }

  std::array<std::uint32_t, 9> begin_{}, end_{};
  std::size_t size_ = 0;
  std::size_t groups_ = 0;
  std::vector<std::uint32_t> group_start_, group_lanes_;  ///< per group: first sorted point, lane mask
  std::vector<std::uint64_t> keys_;  ///< survivors: squared distance bits << 32 | cloud index
};

/// Whether the search over the block within `ring` of sorted point s's cell is exact (see the header).
inline bool Settled(const SortedGrid& grid, std::uint32_t s, const std::array<std::int64_t, 3>& idx, std::int64_t ring,
             double radius, const TopK& best) {
  const std::array<double, 3> coord{grid.frame.Coord(grid.x[s], 0), grid.frame.Coord(grid.y[s], 1),
                                    grid.frame.Coord(grid.z[s], 2)};
  const double b = grid.frame.Bound(coord, idx, ring);
  return b >= radius || (best.Full() && static_cast<double>(best.Worst()) < b * b);
}

/// The widened search of sorted point s (its 3×3×3 block did not settle): with k found, the k-th
/// distance so far bounds the answer's, and a block reaching that far settles it; without, the
/// block doubles (a sparse place: its neighbours are near or none). Leaves the exact answer in
/// `best`; returns the points scanned.
inline std::size_t Widen(const SortedGrid& grid, std::uint32_t s, const std::array<std::int64_t, 3>& idx,
                  std::int64_t ring_max, double radius, float r2, TopK& best, RowCursors& cursors) {
  std::size_t scanned = 0;
  for (std::int64_t ring = 1; ring < ring_max;) {
    const std::int64_t reach =
        best.Full() ? static_cast<std::int64_t>(std::sqrt(static_cast<double>(best.Worst())) * grid.frame.inv_h) + 1
                    : 2 * ring;
    ring = std::min(std::max(reach, ring + 1), ring_max);
    best.Clear();
    scanned += grid.ScanRing(s, idx, ring, r2, best, cursors);
    if (Settled(grid, s, idx, ring, radius, best)) break;
  }
  return scanned;
}

}  // namespace facet::search::detail
