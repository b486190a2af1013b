#pragma once
/// \file Per-column maps of the voxel space (seed 004 §3.7, §4.3): ground, plant height, density
/// and canopy volume for each (x, y) column of voxels.
///
/// Ground: in each square cell of ground_cell_m, the ground_quantile of the columns' lowest
/// occupied voxels (columns under plants see their leaves first, so a low quantile finds the
/// ground between them; a few voxels below the ground from outliers are passed over). A voxel is
/// plant when it lies more than clearance_voxels above its column's ground voxel.
#include <cstdint>
#include <limits>
#include <vector>

#include "facet/voxel/voxel_grid.hpp"

namespace facet::voxel {

struct ColumnMapConfig {
  double ground_cell_m = 0.5;          ///< [m], > 0: cells of the ground estimate
  double ground_quantile = 0.1;        ///< [-], [0, 1]
  std::uint32_t clearance_voxels = 1;  ///< [voxels], <= 100: voxels above ground still counted as ground
};
void Validate(const ColumnMapConfig& config);

inline constexpr std::int32_t kNoVoxel = std::numeric_limits<std::int32_t>::min();

/// Maps over the columns of the occupied voxels' x–y bounding box; column (c, r) is voxel column
/// (x0 + c, y0 + r), index r·nx + c.
struct ColumnMaps {
  std::int32_t x0 = 0, y0 = 0;
  std::uint32_t nx = 0, ny = 0;
  double voxel_size_m = 0.0;
  std::vector<std::int32_t> ground_key_z;  ///< z key of the ground voxel; kNoVoxel without data
  std::vector<std::int32_t> top_key_z;     ///< z key of the highest plant voxel; kNoVoxel without plant
  std::vector<float> height_m;  ///< [m] plant top above the ground top; 0 without plant, NaN unknown
  std::vector<std::uint32_t> plant_voxels;  ///< plant voxels in the column
  std::vector<float> density;               ///< [-] plant voxels / voxels from ground to top, [0, 1]
  std::size_t plant_voxel_count = 0;
  double canopy_volume_m3 = 0.0;     ///< plant voxels · voxel_size³
  std::vector<VoxelKey> plant_keys;  ///< sorted
};

/// `occupied` need not be sorted; duplicates are counted once. Empty input gives empty maps.
ColumnMaps ComputeColumnMaps(const std::vector<VoxelKey>& occupied, double voxel_size_m,
                             const ColumnMapConfig& config = {});

/// Columns of voxels already known to be plant (ground truth): top, plant voxels, density over
/// the column's plant span and volume; no ground (ground_key_z kNoVoxel, height_m NaN).
ColumnMaps ColumnMapsOfPlants(const std::vector<VoxelKey>& plant_keys, double voxel_size_m);

}  // namespace facet::voxel
