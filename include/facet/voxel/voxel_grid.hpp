#pragma once
/// \file The global sparse voxel space of seed 004 §3.7: world space divided into cubes of a
/// user-chosen edge, each holding the number of points that fell into it. Frames are inserted
/// with their pose (T_world_sensor); the grid is the only state of the field pipeline's map.
///
/// Voxel (i, j, k) covers [i·s, (i+1)·s) × [j·s, (j+1)·s) × [k·s, (k+1)·s), s = voxel_size_m.
/// Keys are packed in 64 bits (21 bits per axis): |i|, |j|, |k| < 2^20 (±52 km at 5 cm);
/// points beyond are counted as out of range, never wrapped.
#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "facet/core/point_cloud.hpp"
#include "facet/core/pose.hpp"

namespace facet::voxel {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey&) const = default;
  auto operator<=>(const VoxelKey&) const = default;
};

struct VoxelGridConfig {
  double voxel_size_m = 0.05;           ///< [m], in [0.001, 100]: edge of a voxel
  std::size_t max_voxels = 50'000'000;  ///< [-], >= 1: inserts stop (status kFull) beyond this
};
void Validate(const VoxelGridConfig& config);

enum class InsertStatus : std::uint8_t { kOk, kBadPose, kFull, kEmpty };
const char* ToString(InsertStatus status);

struct InsertResult {
  InsertStatus status = InsertStatus::kOk;
  std::size_t inserted = 0;      ///< valid points counted into voxels
  std::size_t new_voxels = 0;    ///< voxels that were empty before
  std::size_t out_of_range = 0;  ///< points beyond the key range (skipped)
};

class VoxelGrid {
 public:
  explicit VoxelGrid(const VoxelGridConfig& config = {});

  /// Inserts the valid points of `cloud` (sensor frame) transformed by T_world_sensor. A pose
  /// with a non-finite or non-unit rotation or a non-finite translation inserts nothing
  /// (kBadPose); a cloud without valid points gives kEmpty.
  InsertResult Insert(const PointCloud& cloud, const Pose3& T_world_sensor);
  /// Inserts world-frame points (non-finite ones are skipped).
  InsertResult InsertWorld(const std::vector<Eigen::Vector3f>& points_world);

  double voxel_size_m() const { return config_.voxel_size_m; }
  std::size_t size() const { return counts_.size(); }
  VoxelKey KeyOf(const Eigen::Vector3d& p_world) const;
  Eigen::Vector3d Center(const VoxelKey& key) const;
  /// Points counted in `key` (0 when empty).
  std::uint32_t Count(const VoxelKey& key) const;
  /// Keys of the voxels with at least min_points points, sorted (z fastest is not implied: by x, y, z).
  std::vector<VoxelKey> Occupied(std::uint32_t min_points = 1) const;

 private:
  // The voxel of the previous point of a stream (neighbouring pixels mostly share one): its
  // count is bumped without a hash lookup. Node-based map: the pointer survives rehashing.
  struct LastVoxel {
    std::uint64_t key = 0;
    std::uint32_t* count = nullptr;
  };
  bool Add(const Eigen::Vector3d& p_world, InsertResult& result, LastVoxel& last);

  VoxelGridConfig config_;
  std::unordered_map<std::uint64_t, std::uint32_t> counts_;
};

/// True when the pose's numbers are finite and its quaternion has unit norm (within 1e-6).
bool IsUsablePose(const Pose3& pose);

}  // namespace facet::voxel
