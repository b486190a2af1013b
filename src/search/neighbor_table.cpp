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

#include "detail/block_search.hpp"
#include "detail/cell_size.hpp"
#include "detail/sorted_grid.hpp"
#include "facet/core/validate.hpp"
#include "facet/search/huge_pages.hpp"
#include "facet/search/kd_tree.hpp"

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

using namespace detail;

// Widened rings up to this take their rows from cursors ((2·8 + 1)² of them).
constexpr std::int64_t kCursorReach = 8;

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
    if (!IsFinite(q)) continue;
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
