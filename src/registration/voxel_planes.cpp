#include "voxel_planes.hpp"

#include <algorithm>
#include <cmath>

namespace facet::registration::detail {
namespace {

constexpr std::size_t kMaxLevels = 12;

}  // namespace

CellIndex::CellIndex(std::size_t expected) {
  std::size_t capacity = 16;
  while (capacity < 2 * expected) capacity *= 2;
  keys_.assign(capacity, kEmptyCell);
  slots_.assign(capacity, kNone);
  mask_ = capacity - 1;
}

void CellIndex::Grow() {
  std::vector<std::uint64_t> keys(keys_.size() * 2, kEmptyCell);
  std::vector<std::uint32_t> slots(keys.size(), kNone);
  const std::size_t mask = keys.size() - 1;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == kEmptyCell) continue;
    std::size_t h = CellHash(keys_[i]) & mask;
    while (keys[h] != kEmptyCell) h = (h + 1) & mask;
    keys[h] = keys_[i];
    slots[h] = slots_[i];
  }
  keys_.swap(keys);
  slots_.swap(slots);
  mask_ = mask;
}

namespace {

// The moments of each cell merged into its parent cell (2×2×2 children); returns the parents' index.
CellIndex MergeIntoParents(std::vector<PlaneAccumulator>& moments, std::vector<Eigen::Vector3i>& cells,
                           const Eigen::Vector3d& origin) {
  CellIndex index(moments.size() / 4);
  std::vector<PlaneAccumulator> merged;
  std::vector<Eigen::Vector3i> merged_cells;
  for (std::size_t s = 0; s < moments.size(); ++s) {
    const Eigen::Vector3i c(cells[s].x() >> 1, cells[s].y() >> 1, cells[s].z() >> 1);  // floor(c / 2)
    const std::uint32_t slot = index.Insert(PackCell(c));
    if (slot == merged.size()) {
      merged.emplace_back(origin);
      merged_cells.push_back(c);
    }
    merged[slot] += moments[s];
  }
  moments.swap(merged);
  cells.swap(merged_cells);
  return index;
}

}  // namespace

VoxelPlanes::VoxelPlanes(const std::vector<Eigen::Vector3d>& points, double cell_m, double reach_m,
                         std::size_t min_points, const Eigen::Vector3d& viewpoint) {
  if (points.empty() || !(cell_m > 0.0)) return;
  const Eigen::Vector3d origin = points.front();  // sums about a point of the data (PlaneAccumulator)
  std::vector<PlaneAccumulator> moments;
  std::vector<Eigen::Vector3i> cells;
  Level finest;
  finest.cell_m = cell_m;
  finest.index = CellIndex(points.size() / 4);
  moments.reserve(points.size() / 4);
  cells.reserve(points.size() / 4);
  const double inv_cell = 1.0 / cell_m;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3i c = CellOf(p, inv_cell);
    const std::uint32_t slot = finest.index.Insert(PackCell(c));
    if (slot == moments.size()) {
      moments.emplace_back(origin);
      cells.push_back(c);
    }
    moments[slot].Add(p);
  }
  levels_.push_back(std::move(finest));
  anchors_.reserve(moments.size());
  for (const PlaneAccumulator& m : moments) anchors_.push_back(m.Centroid());
  for (;;) {
    Level& level = levels_.back();
    level.plane_of_slot.assign(moments.size(), CellIndex::kNone);
    level.planes.clear();
    std::size_t planar_points = 0;
    for (std::size_t s = 0; s < moments.size(); ++s) {
      if (moments[s].count() < min_points) continue;
      const PlaneFit fit = moments[s].Fit();
      if (!fit.valid) continue;
      Eigen::Vector3d n = fit.plane.normal;
      if (n.dot(viewpoint - fit.centroid) < 0.0) n = -n;
      level.plane_of_slot[s] = static_cast<std::uint32_t>(level.planes.size());
      const double count = static_cast<double>(moments[s].count());  // >= min_points >= 3
      level.planes.push_back({fit.centroid, n.cast<float>(),
                              static_cast<float>(count * fit.mse / std::max(count - 3.0, 1.0)),
                              static_cast<std::uint32_t>(moments[s].count())});
      planar_points += moments[s].count();
    }
    const bool more = level.cell_m < reach_m && levels_.size() < kMaxLevels && moments.size() > 1;
    // A finest cell too small for the sampling (most points in cells without a plane) is doubled
    // until a quarter of the points lie in a cell with a plane (up to 64 × cell_m).
    if (levels_.size() == 1 && 4 * planar_points < points.size() && level.cell_m < 64.0 * cell_m &&
        moments.size() > 1) {
      level.cell_m *= 2.0;
      level.index = MergeIntoParents(moments, cells, origin);
      continue;
    }
    if (!more) break;
    Level parent;
    parent.cell_m = 2.0 * level.cell_m;
    parent.index = MergeIntoParents(moments, cells, origin);
    levels_.push_back(std::move(parent));
  }
  for (Level& level : levels_) level.inv_cell_m = 1.0 / level.cell_m;
  std::vector<float> thickness;
  thickness.reserve(levels_.front().planes.size());
  for (const CellPlane& plane : levels_.front().planes) thickness.push_back(plane.sigma2);
  if (!thickness.empty()) {
    const auto mid = thickness.begin() + static_cast<std::ptrdiff_t>(thickness.size() / 2);
    std::nth_element(thickness.begin(), mid, thickness.end());
    typical_sigma2_ = *mid;
  }
}

const std::vector<CellPlane>& VoxelPlanes::finest() const {
  static const std::vector<CellPlane> kNoPlanes;
  return levels_.empty() ? kNoPlanes : levels_.front().planes;
}

PlaneMatch VoxelPlanes::Find(const Eigen::Vector3d& p) const { return FindWithSupport(p, 0); }

PlaneMatch VoxelPlanes::FindWithSupport(const Eigen::Vector3d& p, std::size_t min_points) const {
  for (const Level& level : levels_) {
    const std::uint32_t slot = level.index.Find(PackCell(CellOf(p, level.inv_cell_m)));
    if (slot == CellIndex::kNone) continue;
    const std::uint32_t plane = level.plane_of_slot[slot];
    if (plane != CellIndex::kNone && level.planes[plane].count >= min_points)
      return {&level.planes[plane], level.cell_m};
  }
  return {};
}

}  // namespace facet::registration::detail
