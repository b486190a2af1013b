// The sorted voxel grid of the all-points neighbour table (neighbor_table.cpp): the grid frame,
// the valid points in cell order with the cells as index ranges, and the top-k of one query.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "facet/search/huge_pages.hpp"
#include "facet/search/radix_sort.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace facet::search::detail {

constexpr std::int64_t kMaxCellsPerAxis = std::int64_t{1} << 20;  // product of three stays < 2^63

/// The grid: cell side, origin, dimensions (one empty margin cell on each side) and the key
/// (z·ny + y)·nx + x of a position.
struct GridFrame {
  double h = 0.0, inv_h = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< lower corner of the cells at index 1
  std::int64_t nx = 0, ny = 0, nz = 0;

  GridFrame(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell) {
    const double extent = (hi - lo).maxCoeff();
    h = std::max(cell, extent / static_cast<double>(kMaxCellsPerAxis - 3));
    if (!(h > 0.0)) h = 1.0;  // one point, or all at one place
    inv_h = 1.0 / h;
    origin = lo;
    nx = Cells(hi.x() - lo.x()), ny = Cells(hi.y() - lo.y()), nz = Cells(hi.z() - lo.z());
  }
  std::int64_t Cells(double extent) const { return static_cast<std::int64_t>(extent * inv_h) + 3; }
  /// Position in cell units (cell i covers [i, i + 1)).
  double Coord(float v, int axis) const { return (static_cast<double>(v) - origin[axis]) * inv_h + 1.0; }
  static std::int64_t Index(double coord, std::int64_t n) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(coord), 1, n - 2);
  }
  std::uint64_t Key(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
    return static_cast<std::uint64_t>((iz * ny + iy) * nx + ix);
  }
  std::uint64_t KeyOf(const Eigen::Vector3f& p) const {
    return Key(Index(Coord(p.x(), 0), nx), Index(Coord(p.y(), 1), ny), Index(Coord(p.z(), 2), nz));
  }
  /// Distance [m] from a point at cell coordinates (cx, cy, cz) in cell (ix, iy, iz) to the faces
  /// of the block of cells within `ring` of it; a face past the occupied cells does not count.
  double Bound(const std::array<double, 3>& c, const std::array<std::int64_t, 3>& i, std::int64_t ring) const {
    const std::array<std::int64_t, 3> n{nx, ny, nz};
    double b = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (i[a] - ring > 1) b = std::min(b, c[a] - static_cast<double>(i[a] - ring));
      if (i[a] + ring < n[a] - 2) b = std::min(b, static_cast<double>(i[a] + ring + 1) - c[a]);
    }
    return b * h * (1.0 - 1e-6);  // a hair inside: rounding of the cell coordinates
  }
};

/// The k best (squared distance, index) pairs seen so far, ascending, each packed in one key:
/// the squared distance's float bits above the index. Squared distances are >= +0 and never NaN,
/// so their bits order as the floats do, and ties fall to the lower index.
class TopK {
 public:
  explicit TopK(std::size_t k) : k_(k) {}
  static std::uint64_t Pack(float d2, std::uint32_t index) {
    return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(d2)) << 32) | index;
  }
  std::size_t capacity() const { return k_; }
  void Clear() { size_ = 0; }
  void Offer(std::uint64_t key) {
    if (size_ == k_ && key >= key_[size_ - 1]) return;
    std::size_t at = size_ < k_ ? size_++ : size_ - 1;
    while (at > 0 && key < key_[at - 1]) {
      key_[at] = key_[at - 1];
      --at;
    }
    key_[at] = key;
  }
  void Offer(float d2, std::uint32_t index) { Offer(Pack(d2, index)); }
  bool Full() const { return size_ == k_; }
  float Worst() const { return std::bit_cast<float>(static_cast<std::uint32_t>(key_[size_ - 1] >> 32)); }
  /// Candidates farther than this cannot enter.
  float Limit() const { return size_ == k_ ? Worst() : std::numeric_limits<float>::infinity(); }
  std::size_t size() const { return size_; }
  std::uint32_t operator[](std::size_t t) const { return static_cast<std::uint32_t>(key_[t]); }
  /// Replaces the contents by the first n <= capacity() of `keys`, which are ascending.
  void Assign(const std::uint64_t* keys, std::size_t n) {
    std::copy_n(keys, n, key_.begin());
    size_ = n;
  }

 private:
  std::size_t k_;
  std::size_t size_ = 0;
  std::array<std::uint64_t, 64> key_{};
};

/// Cursors into the cell list for the rows (y, z offsets within `reach`) of the widened search,
/// one per row offset, moved forward only while the cells are visited in key order.
struct RowCursors {
  std::int64_t reach = 0;
  std::vector<std::size_t> pos;
  explicit RowCursors(std::int64_t r)
      : reach(r), pos(static_cast<std::size_t>((2 * r + 1) * (2 * r + 1)), 0) {}
};

/// The valid points in cell order (structure of arrays) and the cells as index ranges.
struct SortedGrid {
  static constexpr std::size_t kPad = 3;
  GridFrame frame;
  std::vector<float> x, y, z;
  std::vector<std::uint32_t> original;     ///< sorted position -> cloud index (then kPad zeros)
  std::size_t count = 0;                   ///< sorted points
  std::vector<std::uint64_t> cell_keys;    ///< ascending
  std::vector<std::uint32_t> cell_begin;   ///< cells + 1 offsets into the sorted points

  SortedGrid(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& valid_points,
             const GridFrame& f)
      : frame(f) {
    // The buffers on huge pages (AdviseHugePages): at 2·10⁶ points they are ~100 MiB, and their
    // 4 KiB page faults showed in the profile.
    std::vector<std::uint32_t> valid;
    AssignOnHugePages(valid, valid_points.size(), std::uint32_t{0});
    std::copy(valid_points.begin(), valid_points.end(), valid.begin());
    std::vector<std::uint64_t> keys;
    AssignOnHugePages(keys, valid.size(), std::uint64_t{0});
    for (std::size_t i = 0; i < valid.size(); ++i) keys[i] = frame.KeyOf(points[valid[i]]);
    StableSortByKey(keys, valid);
    AssignOnHugePages(original, valid.size() + kPad, std::uint32_t{0});  // kPad zeros past the end
    std::copy(valid.begin(), valid.end(), original.begin());
    count = valid.size();
    // kPad zeros past the end: four-wide loads of a row's last points stay inside the arrays.
    AssignOnHugePages(x, count + kPad, 0.0f);
    AssignOnHugePages(y, count + kPad, 0.0f);
    AssignOnHugePages(z, count + kPad, 0.0f);
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Vector3f& p = points[original[i]];
      x[i] = p.x(), y[i] = p.y(), z[i] = p.z();
    }
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (i == 0 || keys[i] != keys[i - 1]) {
        cell_keys.push_back(keys[i]);
        cell_begin.push_back(static_cast<std::uint32_t>(i));
      }
    }
    cell_begin.push_back(static_cast<std::uint32_t>(keys.size()));
  }

  /// Offers the sorted points [begin, end) other than `self` within radius² of (px, py, pz).
  void Scan(std::uint32_t begin, std::uint32_t end, std::uint32_t self, float px, float py, float pz, float r2,
            TopK& best) const {
    // Distances in chunks first (a loop the compiler vectorises), then the rare entries.
    constexpr std::uint32_t kChunk = 64;
    std::array<float, kChunk> d2;
    for (std::uint32_t j0 = begin; j0 < end; j0 += kChunk) {
      const std::uint32_t m = std::min(kChunk, end - j0);
      const float *xs = x.data() + j0, *ys = y.data() + j0, *zs = z.data() + j0;
      for (std::uint32_t t = 0; t < m; ++t) {
        const float dx = xs[t] - px, dy = ys[t] - py, dz = zs[t] - pz;
        d2[t] = dx * dx + dy * dy + dz * dz;
      }
      for (std::uint32_t t = 0; t < m; ++t)
        if (d2[t] <= best.Limit() && d2[t] < r2 && j0 + t != self) best.Offer(d2[t], original[j0 + t]);
    }
  }

  /// The search of one point over the block of cells within `ring`. Rows within `cursors`' reach
  /// start from their cursor (see RowCursors), wider ones by binary search. Returns the number of
  /// points scanned.
  std::size_t ScanRing(std::uint32_t self, const std::array<std::int64_t, 3>& i, std::int64_t ring, float r2,
                       TopK& best, RowCursors& cursors) const {
    const std::int64_t x0 = std::max<std::int64_t>(i[0] - ring, 0), x1 = std::min(i[0] + ring, frame.nx - 1);
    const std::int64_t cap = cursors.reach;
    std::size_t scanned = 0;
    for (std::int64_t zz = std::max<std::int64_t>(i[2] - ring, 0); zz <= std::min(i[2] + ring, frame.nz - 1); ++zz)
      for (std::int64_t yy = std::max<std::int64_t>(i[1] - ring, 0); yy <= std::min(i[1] + ring, frame.ny - 1);
           ++yy) {
        const std::uint64_t lo = frame.Key(x0, yy, zz), hi = frame.Key(x1, yy, zz);
        std::size_t a = 0;
        if (ring <= cap) {
          // This row's cursor: the first cell at or after x = ix − reach in the row; those keys grow
          // with the visited cell's key, so the cursor only moves forward (galloping).
          std::size_t& at =
              cursors.pos[static_cast<std::size_t>((zz - i[2] + cap) * (2 * cap + 1) + (yy - i[1] + cap))];
          at = Gallop(at, frame.Key(std::max<std::int64_t>(i[0] - cap, 0), yy, zz));
          a = at;
          while (a < cell_keys.size() && cell_keys[a] < lo) ++a;
        } else {
          a = static_cast<std::size_t>(std::lower_bound(cell_keys.begin(), cell_keys.end(), lo) -
                                       cell_keys.begin());
        }
        std::size_t e = a;
        while (e < cell_keys.size() && cell_keys[e] <= hi) ++e;
        if (a == e) continue;
        Scan(cell_begin[a], cell_begin[e], self, x[self], y[self], z[self], r2, best);
        scanned += cell_begin[e] - cell_begin[a];
      }
    return scanned;
  }

  /// The first cell at or after `from` whose key is >= target (all before `from` are below it).
  std::size_t Gallop(std::size_t from, std::uint64_t target) const {
    const std::size_t n = cell_keys.size();
    if (from >= n || cell_keys[from] >= target) return from;
    std::size_t lo = from, step = 1;  // cell_keys[lo] < target
    while (lo + step < n && cell_keys[lo + step] < target) lo += step, step *= 2;
    const std::size_t hi = std::min(lo + step, n);
    return static_cast<std::size_t>(std::lower_bound(cell_keys.begin() + static_cast<std::ptrdiff_t>(lo) + 1,
                                                     cell_keys.begin() + static_cast<std::ptrdiff_t>(hi),
                                                     target) -
                                    cell_keys.begin());
  }
};

/// Cell coordinates (x, y, z) of a cell key.
inline std::array<std::int64_t, 3> CellIndex(const GridFrame& f, std::uint64_t key) {
  const auto k = static_cast<std::int64_t>(key);
  return {k % f.nx, (k / f.nx) % f.ny, k / (f.nx * f.ny)};
}

#if defined(__SSE2__)
/// Stores the packed keys (the bits of d² above the cloud index, as TopK::Pack) of four candidates,
/// `d` their squared distances and `original` their cloud indices, at out[n], out[n + 1], … and
/// advances n by the lanes set in `mask` (bit l: lane l is kept): a compaction without a loop over
/// the lanes. `out` must have room for four keys past n.
inline void StoreKeptKeys(__m128i original, __m128 d, unsigned mask, std::uint64_t* out, std::size_t& n) {
  const __m128i k01 = _mm_unpacklo_epi32(original, _mm_castps_si128(d));
  const __m128i k23 = _mm_unpackhi_epi32(original, _mm_castps_si128(d));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out + n), k01);
  n += mask & 1u;
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out + n), _mm_unpackhi_epi64(k01, k01));
  n += (mask >> 1) & 1u;
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out + n), k23);
  n += (mask >> 2) & 1u;
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out + n), _mm_unpackhi_epi64(k23, k23));
  n += (mask >> 3) & 1u;
}
#endif

}  // namespace facet::search::detail
