// All-points k nearest within a radius over a sorted voxel grid (see neighbor_table.hpp).
#include "facet/search/neighbor_table.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "facet/core/validate.hpp"
#include "facet/search/kd_tree.hpp"
#include "facet/search/huge_pages.hpp"
#include "facet/search/radix_sort.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace facet::search {

void Validate(const NeighborTableConfig& c) {
  constexpr const char* kName = "NeighborTableConfig";
  RequireConfig(kName, c.k >= 1 && c.k <= 64, "k", static_cast<double>(c.k), "in 1..64");
  RequireConfig(kName, std::isfinite(c.radius_m) && c.radius_m > 0.0f, "radius_m", c.radius_m, "finite and > 0");
  RequireConfig(kName, std::isfinite(c.cell_occupancy) && c.cell_occupancy > 0.0, "cell_occupancy",
                c.cell_occupancy, "finite and > 0");
  RequireConfig(kName, c.max_subdivision >= 1 && c.max_subdivision <= 1024, "max_subdivision",
                c.max_subdivision, "in 1..1024");
}

namespace {

constexpr std::int64_t kMaxCellsPerAxis = std::int64_t{1} << 20;  // product of three stays < 2^63
// Widened rings up to this take their rows from cursors ((2·8 + 1)² of them).
constexpr std::int64_t kCursorReach = 8;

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

/// Points per cell of side h as seen from a random point (Σc²/Σc), estimated on an evenly
/// strided sample of at most ~32 k points: with a sample fraction 1/s a cell of c points shows
/// about c/s of them, and s·Σc_s(c_s − 1)/Σc_s + 1 is unbiased under that thinning.
double PointsPerCell(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& valid,
                     const GridFrame& frame) {
  const std::size_t stride = std::max<std::size_t>(1, valid.size() / 32768);
  std::vector<std::uint64_t> keys;
  keys.reserve(valid.size() / stride + 1);
  for (std::size_t i = 0; i < valid.size(); i += stride) keys.push_back(frame.KeyOf(points[valid[i]]));
  // Equal keys side by side: the radix sort over the varying bits (std::sort's compares were ~2 %
  // of a 228 k-point run's instructions, five trial sides of 32 k keys each).
  std::vector<std::uint32_t> unused(keys.size(), 0);
  StableSortByKey(keys, unused);
  double pairs = 0.0;
  for (std::size_t a = 0; a < keys.size();) {
    std::size_t b = a;
    while (b < keys.size() && keys[b] == keys[a]) ++b;
    const auto c = static_cast<double>(b - a);
    pairs += c * (c - 1.0);
    a = b;
  }
  return static_cast<double>(stride) * pairs / static_cast<double>(keys.size()) + 1.0;
}

/// The cell side at which a cell holds about `target` points (see PointsPerCell), in
/// [radius / max_subdivision, radius]. Occupancy scales as h^D, D = 2 on a thin surface, up to 3
/// in a noisy slab seen at a scale below its thickness: D starts at 2 and is re-estimated from
/// each pair of trials (a secant in log-log), a few sample sorts in all.
double ChooseCellSize(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& valid,
                      const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double radius, double target,
                      std::uint32_t max_subdivision) {
  const double h_min = radius / static_cast<double>(max_subdivision);
  double h = radius;
  double occupancy = PointsPerCell(points, valid, GridFrame(lo, hi, h));
  double dim = 2.0;
  for (int trial = 0; trial < 5 && occupancy > 1.25 * target && h > h_min; ++trial) {
    const double h_next = std::clamp(h * std::pow(target / occupancy, 1.0 / dim), h_min, radius);
    const double next = PointsPerCell(points, valid, GridFrame(lo, hi, h_next));
    if (next < occupancy && h_next < h) dim = std::clamp(std::log(occupancy / next) / std::log(h / h_next), 1.0, 3.0);
    h = h_next;
    occupancy = next;
    if (occupancy < target / 1.25) {  // overshot: step back up along the measured slope
      h = std::min(radius, h * std::pow(target / occupancy, 1.0 / dim));
      break;
    }
  }
  return h;
}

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

/// The comparators of Batcher's odd-even merge sort of N (a power of two) inputs: 19 for 8, 63
/// for 16 (K. E. Batcher, "Sorting networks and their applications", AFIPS SJCC 1968).
template <std::size_t N, std::size_t C>
constexpr std::array<std::pair<std::uint8_t, std::uint8_t>, C> BatcherPairs() {
  std::array<std::pair<std::uint8_t, std::uint8_t>, C> out{};
  std::size_t c = 0;
  for (std::size_t p = 1; p < N; p *= 2)
    for (std::size_t k = p; k >= 1; k /= 2)
      for (std::size_t j = k % p; j + k < N; j += 2 * k)
        for (std::size_t i = 0; i < k && i + j + k < N; ++i)
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p)) {
            if (c < C) out[c] = {static_cast<std::uint8_t>(i + j), static_cast<std::uint8_t>(i + j + k)};
            ++c;
          }
  if (c != C) throw std::logic_error("BatcherPairs: comparator count");  // at compile time: not constant
  return out;
}
template <std::size_t N>
constexpr auto kBatcher = BatcherPairs<N, N == 8 ? 19 : 63>();

/// Sorts keys[0, n), n <= N (8 or 16), ascending with a sorting network on N slots (the rest
/// filled with the largest key, in a local copy): compare-exchanges without branches,
/// where the insertion sort of ~14 survivors mispredicted about once per key. Keys are distinct
/// (the index is in their low bits), so the order is the same as any sort's.
template <std::size_t N>
void SortNetwork(std::uint64_t* keys, std::size_t n) {
  std::array<std::uint64_t, N> v;
  v.fill(~std::uint64_t{0});
  std::copy_n(keys, n, v.begin());
  constexpr const auto& pairs = kBatcher<N>;
#pragma GCC unroll 64
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const std::uint64_t a = v[pairs[c].first], b = v[pairs[c].second];
    v[pairs[c].first] = a < b ? a : b;
    v[pairs[c].second] = a < b ? b : a;
  }
  std::copy_n(v.begin(), n, keys);
}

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
        const __m128i o = _mm_loadu_si128(reinterpret_cast<const __m128i*>(original + j));
        const __m128i k01 = _mm_unpacklo_epi32(o, _mm_castps_si128(d));
        const __m128i k23 = _mm_unpackhi_epi32(o, _mm_castps_si128(d));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(keys + n), k01);
        n += mask & 1u;
        _mm_storel_epi64(reinterpret_cast<__m128i*>(keys + n), _mm_unpackhi_epi64(k01, k01));
        n += (mask >> 1) & 1u;
        _mm_storel_epi64(reinterpret_cast<__m128i*>(keys + n), k23);
        n += (mask >> 2) & 1u;
        _mm_storel_epi64(reinterpret_cast<__m128i*>(keys + n), _mm_unpackhi_epi64(k23, k23));
        n += (mask >> 3) & 1u;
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

/// Cell coordinates (x, y, z) of a cell key.
std::array<std::int64_t, 3> CellIndex(const GridFrame& f, std::uint64_t key) {
  const auto k = static_cast<std::int64_t>(key);
  return {k % f.nx, (k / f.nx) % f.ny, k / (f.nx * f.ny)};
}

/// Whether the search over the block within `ring` of sorted point s's cell is exact (see the header).
bool Settled(const SortedGrid& grid, std::uint32_t s, const std::array<std::int64_t, 3>& idx, std::int64_t ring,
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
std::size_t Widen(const SortedGrid& grid, std::uint32_t s, const std::array<std::int64_t, 3>& idx,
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

/// A sample point of the cell-size check: its position and its exact k-th nearest squared
/// distance within the radius (+inf when fewer than k are within it).
struct KthSample {
  std::array<float, 3> p{};
  float kth_d2 = std::numeric_limits<float>::infinity();
};

/// The exact k-th neighbour distance of an evenly strided sample of ~1000 sorted points (in sorted
/// order). The k-th distance decides for any cell side whether the point's 3×3×3 block settles
/// (WidenedShare), so the check needs no grid per trial side.
std::vector<KthSample> SampleKth(const SortedGrid& grid, double radius, float r2, TopK& best, Block& block) {
  const std::size_t n = grid.count;
  const std::size_t stride = std::max<std::size_t>(1, n / 1000);
  const auto ring_max = static_cast<std::int64_t>(std::ceil(radius / grid.frame.h)) + 1;
  RowCursors no_cursors(0);  // every widened row by binary search (a thousand points)
  std::vector<KthSample> sample;
  for (std::size_t s = stride / 2; s < n; s += stride) {
    const auto c = static_cast<std::size_t>(
        std::upper_bound(grid.cell_begin.begin(), grid.cell_begin.end(), static_cast<std::uint32_t>(s)) -
        grid.cell_begin.begin() - 1);
    const std::uint64_t key = grid.cell_keys[c];
    std::array<std::uint32_t, 9> begin{}, end{};
    for (std::size_t r = 0; r < 9; ++r) {
      const auto lo_key = static_cast<std::uint64_t>(static_cast<std::int64_t>(key) +
                                                     (static_cast<std::int64_t>(r) / 3 - 1) * grid.frame.nx * grid.frame.ny +
                                                     (static_cast<std::int64_t>(r) % 3 - 1) * grid.frame.nx - 1);
      const auto a = std::lower_bound(grid.cell_keys.begin(), grid.cell_keys.end(), lo_key);
      const auto b = std::upper_bound(a, grid.cell_keys.end(), lo_key + 2);
      begin[r] = grid.cell_begin[static_cast<std::size_t>(a - grid.cell_keys.begin())];
      end[r] = grid.cell_begin[static_cast<std::size_t>(b - grid.cell_keys.begin())];
    }
    const auto self = static_cast<std::uint32_t>(s);
    const std::array<std::int64_t, 3> idx = CellIndex(grid.frame, key);
    block.Gather(grid, begin, end);
    block.Search(grid, self, std::nextafter(r2, 0.0f), r2, best);
    if (!Settled(grid, self, idx, 1, radius, best)) Widen(grid, self, idx, ring_max, radius, r2, best, no_cursors);
    sample.push_back({{grid.x[s], grid.y[s], grid.z[s]},
                      best.Full() ? best.Worst() : std::numeric_limits<float>::infinity()});
  }
  return sample;
}

/// The share of the sample whose 3×3×3 block in a grid of this frame would not settle (Settled):
/// the block then holds every point within b, its distance to the block's faces, so it settles
/// exactly when b >= radius or the k-th distance is below b.
double WidenedShare(const std::vector<KthSample>& sample, const GridFrame& frame, double radius) {
  if (sample.empty()) return 0.0;
  const std::array<std::int64_t, 3> n{frame.nx, frame.ny, frame.nz};
  std::size_t widened = 0;
  for (const KthSample& q : sample) {
    std::array<double, 3> c{};
    std::array<std::int64_t, 3> i{};
    for (int a = 0; a < 3; ++a) c[a] = frame.Coord(q.p[a], a), i[a] = GridFrame::Index(c[a], n[a]);
    const double b = frame.Bound(c, i, 1);
    if (!(b >= radius || static_cast<double>(q.kth_d2) < b * b)) ++widened;
  }
  return static_cast<double>(widened) / static_cast<double>(sample.size());
}

}  // namespace

NeighborTable KNearestWithinRadius(const PointCloud& cloud, const NeighborTableConfig& config) {
  Validate(config);
  if (cloud.size() >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("KNearestWithinRadius: cloud has 2^32-1 points or more");
  NeighborTable table;
  table.k = config.k;
  // The n·k row table of a 2·10⁶-point cloud is 64 MiB: 16 k page faults of 4 KiB each on first
  // touch, 32 of 2 MiB on huge pages.
  AssignOnHugePages(table.neighbors, cloud.size() * config.k, kNoNeighbor);
  std::vector<std::uint32_t> valid;
  ReserveOnHugePages(valid, cloud.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& q = cloud.points[i];
    if (!(std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z())))
      continue;  // cloud.IsValid(i)
    valid.push_back(static_cast<std::uint32_t>(i));
    const Eigen::Vector3d p = q.cast<double>();
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (valid.empty()) return table;

  const double radius = config.radius_m;
  const double target = std::max(1.0, config.cell_occupancy * static_cast<double>(config.k));
  double h = ChooseCellSize(cloud.points, valid, lo, hi, radius, target, config.max_subdivision);
  const float r2 = config.radius_m * config.radius_m;
  TopK best(config.k);
  Block block;
  // Occupancy does not see anisotropy (scan lines, a noisy slab): when more than 5 % of a sample
  // would need the widened search, the cells grow by 1.4× (at most four times, never past δ). The
  // sample's k-th distances come from the first grid and decide every trial side (WidenedShare),
  // so the grid is sorted again only once, for the side chosen.
  std::optional<SortedGrid> built;
  built.emplace(cloud.points, valid, GridFrame(lo, hi, h));
  if (h < radius) {
    const std::vector<KthSample> sample = SampleKth(*built, radius, r2, best, block);
    double chosen = h;
    for (int attempt = 0; attempt < 4 && chosen < radius && WidenedShare(sample, GridFrame(lo, hi, chosen), radius) > 0.05;
         ++attempt)
      chosen = std::min(radius, 1.4 * chosen);
    if (chosen != h) built.emplace(cloud.points, valid, GridFrame(lo, hi, chosen));
  }
  const SortedGrid& grid = *built;
  table.cell_size_m = static_cast<float>(grid.frame.h);

  const auto ring_max = static_cast<std::int64_t>(std::ceil(radius / grid.frame.h)) + 1;
  const std::int64_t nx = grid.frame.nx, nxy = grid.frame.nx * grid.frame.ny;
  std::array<std::size_t, 9> cursor{};  // per row of the 3×3×3 block: first cell not before it
  RowCursors row_cursors(std::min<std::int64_t>(ring_max, kCursorReach));
  float hint = r2;  // the previous point's k-th squared distance, widened: its neighbours' is similar
  const std::size_t cells = grid.cell_keys.size();
  const float below_r2 = std::nextafter(r2, 0.0f);  // strictly inside the radius, as an inclusive limit
  const std::array<std::int64_t, 3> n_axis{grid.frame.nx, grid.frame.ny, grid.frame.nz};
  for (std::size_t c = 0; c < cells; ++c) {
    const auto key = static_cast<std::int64_t>(grid.cell_keys[c]);
    const std::array<std::int64_t, 3> idx = CellIndex(grid.frame, grid.cell_keys[c]);
    std::array<std::uint32_t, 9> begin{}, end{};
    for (int r = 0; r < 9; ++r) {
      const auto lo_key = static_cast<std::uint64_t>(key + (r / 3 - 1) * nxy + (r % 3 - 1) * nx - 1);
      std::size_t& a = cursor[static_cast<std::size_t>(r)];
      while (a < cells && grid.cell_keys[a] < lo_key) ++a;
      std::size_t b = a;
      while (b < cells && grid.cell_keys[b] <= lo_key + 2) ++b;
      begin[static_cast<std::size_t>(r)] = grid.cell_begin[a];
      end[static_cast<std::size_t>(r)] = grid.cell_begin[b];
    }
    block.Gather(grid, begin, end);
    // Grid.Bound for ring 1, its per-cell part hoisted: the faces of the 3×3×3 block in cell
    // coordinates (infinitely far where the block reaches past the occupied cells).
    std::array<double, 3> face_lo{}, face_hi{};
    for (int a = 0; a < 3; ++a) {
      face_lo[a] =
          idx[a] - 1 > 1 ? static_cast<double>(idx[a] - 1) : -std::numeric_limits<double>::infinity();
      face_hi[a] = idx[a] + 1 < n_axis[a] - 2 ? static_cast<double>(idx[a] + 2)
                                              : std::numeric_limits<double>::infinity();
    }
    for (std::uint32_t s = grid.cell_begin[c]; s < grid.cell_begin[c + 1]; ++s) {
      block.Search(grid, s, below_r2, hint, best);
      table.candidates += block.size();
      hint = best.Full() ? 1.21f * best.Worst() : r2;
      double b = std::numeric_limits<double>::infinity();
      const std::array<float, 3> v{grid.x[s], grid.y[s], grid.z[s]};
      for (int a = 0; a < 3; ++a) {
        const double coord = grid.frame.Coord(v[a], a);
        b = std::min(b, std::min(coord - face_lo[a], face_hi[a] - coord));
      }
      b = b * grid.frame.h * (1.0 - 1e-6);  // as Grid.Bound: a hair inside
      if (!(b >= radius || (best.Full() && static_cast<double>(best.Worst()) < b * b))) {
        ++table.widened;
        table.candidates += Widen(grid, s, idx, ring_max, radius, r2, best, row_cursors);
      }
      std::uint32_t* row = table.neighbors.data() + static_cast<std::size_t>(grid.original[s]) * config.k;
      for (std::size_t t = 0; t < best.size(); ++t) row[t] = best[t];
    }
  }
  return table;
}

NeighborTable KNearestWithinRadiusKdTree(const PointCloud& cloud, std::size_t k, float radius) {
  NeighborTable out;
  out.k = k;
  out.neighbors.assign(cloud.size() * k, kNoNeighbor);
  const KdTree tree(cloud);
  std::vector<Neighbor> found;
  const float r2 = radius * radius;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    tree.Nearest(cloud.points[i], k + 1, found);
    std::size_t t = 0;
    for (const auto& nb : found) {
      if (nb.index == i) continue;
      if (t == k || !(nb.squared_distance < r2)) break;
      out.neighbors[i * k + t++] = nb.index;
    }
  }
  return out;
}

}  // namespace facet::search
