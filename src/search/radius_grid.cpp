// Radius gathers over the sorted voxel grid (see radius_grid.hpp).
#include "facet/search/radius_grid.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "detail/sorted_grid.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace facet::search {

struct RadiusGrid::Impl {
  detail::SortedGrid grid;
  /// Per row (y, z) of cells, key (z·ny + y), the first cell of the row or after it, one more at the
  /// end; empty where ny·nz is too large for the points (then rows are found by binary search).
  std::vector<std::uint32_t> row_first;
};

namespace {

/// Rows one gather takes at most, whatever the caller allows (a fixed array of their ranges).
constexpr std::size_t kMaxRows = 256;

detail::SortedGrid BuildRadiusGrid(const PointCloud& cloud, double cell_m) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m))
    throw std::invalid_argument("RadiusGrid: cell_m must be finite and > 0, got " + std::to_string(cell_m));
  if (cloud.size() >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("RadiusGrid: cloud has 2^32-1 points or more");
  std::vector<std::uint32_t> valid;
  valid.reserve(cloud.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    valid.push_back(static_cast<std::uint32_t>(i));
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (valid.empty()) lo = hi = Eigen::Vector3d::Zero();
  return detail::SortedGrid(cloud.points, valid, detail::GridFrame(lo, hi, cell_m));
}

}  // namespace

RadiusGrid::RadiusGrid(const PointCloud& cloud, double cell_m)
    : impl_(std::make_unique<Impl>(Impl{BuildRadiusGrid(cloud, cell_m), {}})) {
  const detail::SortedGrid& g = impl_->grid;
  const double rows = static_cast<double>(g.frame.ny) * static_cast<double>(g.frame.nz);
  if (rows > 4.0 * static_cast<double>(g.count) + 4096.0) return;  // O(points) memory at most
  impl_->row_first.resize(static_cast<std::size_t>(rows) + 1);
  std::size_t c = 0;
  for (std::size_t r = 0; r < impl_->row_first.size(); ++r) {
    const auto row_key = static_cast<std::uint64_t>(r) * static_cast<std::uint64_t>(g.frame.nx);
    while (c < g.cell_keys.size() && g.cell_keys[c] < row_key) ++c;
    impl_->row_first[r] = static_cast<std::uint32_t>(c);
  }
}
RadiusGrid::~RadiusGrid() = default;
RadiusGrid::RadiusGrid(RadiusGrid&&) noexcept = default;
RadiusGrid& RadiusGrid::operator=(RadiusGrid&&) noexcept = default;

std::size_t RadiusGrid::size() const { return impl_->grid.count; }
double RadiusGrid::cell_size_m() const { return impl_->grid.frame.h; }

bool RadiusGrid::Within(const Eigen::Vector3f& query, float max_squared, std::size_t max_rows,
                        std::vector<std::uint64_t>& keys) const {
  const detail::SortedGrid& g = impl_->grid;
  const detail::GridFrame& f = g.frame;
  if (!(max_squared >= 0.0f) || !std::isfinite(max_squared) || !query.allFinite() || max_rows == 0) return false;
  if (g.count == 0) return true;
  // A point within the radius has, per axis, a cell coordinate within radius / h of the query's
  // (a point's cell is the floor of its coordinate); the radius widened by a hair covers the
  // rounding of the float squared distance and of the cell coordinates.
  const double radius = std::sqrt(static_cast<double>(max_squared)) * (1.0 + 1e-6);
  const std::array<std::int64_t, 3> n{f.nx, f.ny, f.nz};
  std::array<std::int64_t, 3> lo{}, hi{};
  std::array<double, 3> c{};
  for (int a = 0; a < 3; ++a) c[a] = f.Coord(query[a], a);
  const double reach = radius * f.inv_h;  // [cells]
  for (int a = 0; a < 3; ++a) {
    // Cells [floor(c − r/h), floor(c + r/h)], clipped to the grid (its margin cells are empty).
    const double l = std::floor(c[a] - reach), h = std::floor(c[a] + reach);
    lo[a] = l < 0.0 ? 0 : static_cast<std::int64_t>(std::min(l, static_cast<double>(n[a] - 1)));
    hi[a] = h > static_cast<double>(n[a] - 1) ? n[a] - 1 : static_cast<std::int64_t>(std::max(h, 0.0));
    if (l > static_cast<double>(n[a] - 1) || h < 0.0) return true;  // the ball misses the grid
  }
  const auto rows = static_cast<double>(hi[1] - lo[1] + 1) * static_cast<double>(hi[2] - lo[2] + 1);
  if (rows > static_cast<double>(std::min(max_rows, kMaxRows))) return false;
  // The rows' point ranges first (ascending keys: each search starts where the last one ended),
  // then one resize of `keys` for all of them and a scan without reallocation.
  std::array<std::uint32_t, 2 * kMaxRows> ranges{};
  std::size_t count = 0, total = 0;
  const std::vector<std::uint32_t>& row_first = impl_->row_first;
  auto from = g.cell_keys.begin();
  for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
      const std::uint64_t first = f.Key(lo[0], y, z), last = f.Key(hi[0], y, z);
      if (!row_first.empty()) {
        const auto row = static_cast<std::size_t>(z * f.ny + y);
        const auto row_begin = g.cell_keys.begin() + row_first[row], row_end = g.cell_keys.begin() + row_first[row + 1];
        if (row_begin == row_end) continue;
        from = std::lower_bound(row_begin, row_end, first);
      } else {
        from = std::lower_bound(from, g.cell_keys.end(), first);
      }
      auto to = from;
      while (to != g.cell_keys.end() && *to <= last) ++to;
      const std::uint32_t b = g.cell_begin[static_cast<std::size_t>(from - g.cell_keys.begin())];
      const std::uint32_t e = g.cell_begin[static_cast<std::size_t>(to - g.cell_keys.begin())];
      if (b < e) ranges[2 * count] = b, ranges[2 * count + 1] = e, ++count, total += e - b;
      from = to;
    }
  const std::size_t start = keys.size();
  keys.resize(start + total + 4);  // + 4: a group's four stores past the last kept key
  std::uint64_t* out = keys.data() + start;
  std::size_t kept = 0;
  const float *xs = g.x.data(), *ys = g.y.data(), *zs = g.z.data();
  const std::uint32_t* original = g.original.data();
#if defined(__SSE2__)
  // Four at a time (the sorted arrays are padded by SortedGrid::kPad; lanes past a range's end are
  // masked off), the same operations as the scalar loop, as detail::Block's survivors.
  const __m128 vx = _mm_set1_ps(query.x()), vy = _mm_set1_ps(query.y()), vz = _mm_set1_ps(query.z());
  const __m128 vl = _mm_set1_ps(max_squared);
  for (std::size_t r = 0; r < count; ++r) {
    const std::uint32_t e = ranges[2 * r + 1];
    for (std::uint32_t j = ranges[2 * r]; j < e; j += 4) {
      const __m128 dx = _mm_sub_ps(vx, _mm_loadu_ps(xs + j));
      const __m128 dy = _mm_sub_ps(vy, _mm_loadu_ps(ys + j));
      const __m128 dz = _mm_sub_ps(vz, _mm_loadu_ps(zs + j));
      const __m128 d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      const auto mask = static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(d, vl))) &
                        ((1u << std::min(e - j, 4u)) - 1u);
      if (mask == 0) continue;
      detail::StoreKeptKeys(_mm_loadu_si128(reinterpret_cast<const __m128i*>(original + j)), d, mask, out, kept);
    }
  }
#else
  const float qx = query.x(), qy = query.y(), qz = query.z();
  for (std::size_t r = 0; r < count; ++r)
    for (std::uint32_t j = ranges[2 * r]; j < ranges[2 * r + 1]; ++j) {
      const float dx = qx - xs[j], dy = qy - ys[j], dz = qz - zs[j];
      const float d2 = dx * dx + dy * dy + dz * dz;
      out[kept] = (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(d2)) << 32) | original[j];
      kept += static_cast<std::size_t>(d2 <= max_squared);
    }
#endif
  keys.resize(start + kept);
  return true;
}

}  // namespace facet::search
