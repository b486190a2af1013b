// Ground, plant height, density and canopy volume per voxel column.
#include "facet/voxel/columns.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace facet::voxel {
namespace {

std::vector<VoxelKey> SortedUnique(std::vector<VoxelKey> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

// The x–y bounding box of non-empty `keys` as the maps' columns.
void SetBox(const std::vector<VoxelKey>& keys, ColumnMaps& m) {
  std::int32_t x1 = keys.front().x, y1 = keys.front().y;
  m.x0 = x1;
  m.y0 = y1;
  for (const VoxelKey& k : keys) {
    m.x0 = std::min(m.x0, k.x), x1 = std::max(x1, k.x);
    m.y0 = std::min(m.y0, k.y), y1 = std::max(y1, k.y);
  }
  m.nx = static_cast<std::uint32_t>(x1 - m.x0 + 1);
  m.ny = static_cast<std::uint32_t>(y1 - m.y0 + 1);
}

std::size_t ColumnOf(const ColumnMaps& m, const VoxelKey& k) {
  return static_cast<std::size_t>(k.y - m.y0) * m.nx + static_cast<std::size_t>(k.x - m.x0);
}

}  // namespace

void Validate(const ColumnMapConfig& c) {
  if (!(c.ground_cell_m > 0) || !std::isfinite(c.ground_cell_m))
    throw std::invalid_argument("ColumnMapConfig.ground_cell_m = " + std::to_string(c.ground_cell_m) +
                                " must be > 0");
  if (!(c.ground_quantile >= 0 && c.ground_quantile <= 1))
    throw std::invalid_argument("ColumnMapConfig.ground_quantile = " + std::to_string(c.ground_quantile) +
                                " must be in [0, 1]");
  if (c.clearance_voxels > 100)
    throw std::invalid_argument("ColumnMapConfig.clearance_voxels = " + std::to_string(c.clearance_voxels) +
                                " must be <= 100");
}

ColumnMaps ComputeColumnMaps(const std::vector<VoxelKey>& occupied_in, double voxel_size_m,
                             const ColumnMapConfig& config) {
  Validate(config);
  if (!(voxel_size_m > 0) || !std::isfinite(voxel_size_m))
    throw std::invalid_argument("ComputeColumnMaps: voxel_size_m = " + std::to_string(voxel_size_m) +
                                " must be > 0");
  ColumnMaps m;
  m.voxel_size_m = voxel_size_m;
  if (occupied_in.empty()) return m;
  const std::vector<VoxelKey> occupied = SortedUnique(occupied_in);
  SetBox(occupied, m);
  const std::size_t columns = std::size_t{m.nx} * m.ny;
  auto column = [&](const VoxelKey& k) { return ColumnOf(m, k); };
  std::vector<std::int32_t> lowest(columns, kNoVoxel);
  for (const VoxelKey& k : occupied) {  // sorted by (x, y, z): the first of a column is its lowest
    std::int32_t& low = lowest[column(k)];
    if (low == kNoVoxel) low = k.z;
  }
  // Ground per cell: a low quantile of the columns' lowest voxels.
  const auto cell_voxels = std::max<std::int64_t>(1, std::llround(config.ground_cell_m / voxel_size_m));
  auto cell_of = [&](std::size_t c) {
    const std::int64_t cx = static_cast<std::int64_t>(c % m.nx) / cell_voxels;
    const std::int64_t cy = static_cast<std::int64_t>(c / m.nx) / cell_voxels;
    return std::pair(cx, cy);
  };
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::int32_t>> cells;
  for (std::size_t c = 0; c < columns; ++c)
    if (lowest[c] != kNoVoxel) cells[cell_of(c)].push_back(lowest[c]);
  std::map<std::pair<std::int64_t, std::int64_t>, std::int32_t> cell_ground;
  for (auto& [cell, lows] : cells) {
    const auto at =
        static_cast<std::size_t>(std::floor(config.ground_quantile * static_cast<double>(lows.size() - 1)));
    std::nth_element(lows.begin(), lows.begin() + static_cast<std::ptrdiff_t>(at), lows.end());
    cell_ground[cell] = lows[at];
  }
  m.ground_key_z.assign(columns, kNoVoxel);
  m.top_key_z.assign(columns, kNoVoxel);
  m.height_m.assign(columns, std::numeric_limits<float>::quiet_NaN());
  m.plant_voxels.assign(columns, 0);
  m.density.assign(columns, 0.0f);
  for (std::size_t c = 0; c < columns; ++c)
    if (lowest[c] != kNoVoxel) {
      m.ground_key_z[c] = cell_ground[cell_of(c)];
      m.height_m[c] = 0.0f;
    }
  for (const VoxelKey& k : occupied) {
    const std::size_t c = column(k);
    if (k.z <= m.ground_key_z[c] + static_cast<std::int32_t>(config.clearance_voxels)) continue;
    ++m.plant_voxels[c];
    m.top_key_z[c] = std::max(m.top_key_z[c], k.z);
    m.plant_keys.push_back(k);
  }
  for (std::size_t c = 0; c < columns; ++c) {
    if (m.top_key_z[c] == kNoVoxel) continue;
    const std::int32_t span = m.top_key_z[c] - m.ground_key_z[c];
    m.height_m[c] = static_cast<float>(span * voxel_size_m);
    m.density[c] = static_cast<float>(m.plant_voxels[c]) / static_cast<float>(span);
  }
  m.plant_voxel_count = m.plant_keys.size();
  m.canopy_volume_m3 = static_cast<double>(m.plant_voxel_count) * voxel_size_m * voxel_size_m * voxel_size_m;
  return m;
}

ColumnMaps ColumnMapsOfPlants(const std::vector<VoxelKey>& plant_keys, double voxel_size_m) {
  ColumnMaps m;
  m.voxel_size_m = voxel_size_m;
  if (plant_keys.empty()) return m;
  m.plant_keys = SortedUnique(plant_keys);
  SetBox(m.plant_keys, m);
  const std::size_t columns = std::size_t{m.nx} * m.ny;
  m.ground_key_z.assign(columns, kNoVoxel);
  m.top_key_z.assign(columns, kNoVoxel);
  m.height_m.assign(columns, std::numeric_limits<float>::quiet_NaN());
  m.plant_voxels.assign(columns, 0);
  m.density.assign(columns, 0.0f);
  std::vector<std::int32_t> bottom(columns, kNoVoxel);
  for (const VoxelKey& k : m.plant_keys) {
    const std::size_t c = ColumnOf(m, k);
    if (bottom[c] == kNoVoxel) bottom[c] = k.z;
    m.top_key_z[c] = k.z;  // sorted: the last of a column is its top
    ++m.plant_voxels[c];
  }
  for (std::size_t c = 0; c < columns; ++c)
    if (m.plant_voxels[c] > 0)
      m.density[c] =
          static_cast<float>(m.plant_voxels[c]) / static_cast<float>(m.top_key_z[c] - bottom[c] + 1);
  m.plant_voxel_count = m.plant_keys.size();
  m.canopy_volume_m3 = static_cast<double>(m.plant_voxel_count) * voxel_size_m * voxel_size_m * voxel_size_m;
  return m;
}

}  // namespace facet::voxel
