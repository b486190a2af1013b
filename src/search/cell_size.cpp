// The cell side of the sorted grid (see detail/cell_size.hpp).
#include "detail/cell_size.hpp"

#include <algorithm>
#include <cmath>

namespace facet::search::detail {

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

}  // namespace facet::search::detail
