#pragma once
// Private to the registration module: a hash grid of the target for point-to-plane ICP
// (KISS-ICP's voxel hash, with one plane per cell instead of raw points). Each level of a pyramid
// of cells (size h, 2h, 4h, ...) keeps the moments of the target points inside each cell
// (PlaneAccumulator) and the plane they fit; a query looks up its own cell, finest level first,
// one hash probe per level, instead of a kd-tree search per source point per iteration.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "facet/core/plane_accumulator.hpp"

namespace facet::registration::detail {

/// Integer cell coordinates packed into 21 bits per axis (±2^20 cells; beyond, clamped).
inline std::uint64_t PackCell(const Eigen::Vector3i& c) {  // inline: called per point per iteration
  constexpr int kBias = 1 << 20;
  auto axis = [](int v) { return static_cast<std::uint64_t>(std::clamp(v + kBias, 0, 2 * kBias - 1)); };
  return axis(c.x()) << 42 | axis(c.y()) << 21 | axis(c.z());
}
/// floor(p / cell); clamped before the cast, so a point 10^30 m away is not undefined behaviour. The
/// floor is a truncation corrected for negative values: std::floor is a libm call on baseline x86-64.
inline Eigen::Vector3i CellOf(const Eigen::Vector3d& p, double inv_cell_m) {
  auto axis = [&](double v) {
    const double s = std::clamp(v * inv_cell_m, -2.0e9, 2.0e9);
    const int t = static_cast<int>(s);  // towards zero
    return s < static_cast<double>(t) ? t - 1 : t;
  };
  return {axis(p.x()), axis(p.y()), axis(p.z())};
}
/// MurmurHash3's 64-bit finalizer (fmix64): every bit of the key reaches the low bits the table
/// masks. The former (key · 2^64/φ) >> 20 took product bits 20.., which depend only on key bits
/// 0..: x (bits 42..62) reached the index only in tables of 2^22 buckets or more, so below that
/// the cells of one (y, z) column shared a bucket and their probes ran long.
inline std::size_t CellHash(std::uint64_t key) {
  key ^= key >> 33;
  key *= 0xFF51AFD7ED558CCDull;
  key ^= key >> 33;
  key *= 0xC4CEB9FE1A85EC53ull;
  key ^= key >> 33;
  return static_cast<std::size_t>(key);
}
inline constexpr std::uint64_t kEmptyCell = ~std::uint64_t{0};  ///< PackCell never yields it (bit 63 is 0)

/// Open addressing (linear probing, power-of-two capacity) from a packed cell to a dense slot
/// 0, 1, 2, ... in order of first insertion. Faster than std::unordered_map here (no node
/// allocation, one cache line per probe).
class CellIndex {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  explicit CellIndex(std::size_t expected = 16);
  /// The slot of `key`, a new one (== size() before the call) when it was absent.
  std::uint32_t Insert(std::uint64_t key) {
    if (2 * (size_ + 1) > keys_.size()) Grow();  // load factor <= 1/2
    std::size_t h = CellHash(key) & mask_;
    while (keys_[h] != kEmptyCell) {
      if (keys_[h] == key) return slots_[h];
      h = (h + 1) & mask_;
    }
    keys_[h] = key;
    slots_[h] = static_cast<std::uint32_t>(size_);
    return static_cast<std::uint32_t>(size_++);
  }
  std::uint32_t Find(std::uint64_t key) const {  ///< kNone when absent
    std::size_t h = CellHash(key) & mask_;
    while (keys_[h] != kEmptyCell) {
      if (keys_[h] == key) return slots_[h];
      h = (h + 1) & mask_;
    }
    return kNone;
  }
  std::size_t size() const { return size_; }

 private:
  void Grow();
  std::vector<std::uint64_t> keys_;  ///< kEmpty where free
  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0, size_ = 0;
};

/// One target plane: the centroid and unit normal of the target points of a cell [m].
struct CellPlane {
  Eigen::Vector3d centroid;
  Eigen::Vector3f normal;
  /// n·λ1 / (n − 3) of the cell's n points: their scatter about the plane (noise, and the curvature
  /// or edge a cell straddles) [m²].
  float sigma2 = 0.0f;
  std::uint32_t count = 0;  ///< the cell's points
};
struct PlaneMatch {
  const CellPlane* plane = nullptr;  ///< nullptr: no plane in any level's cell of the query
  double cell_m = 0.0;               ///< size of the cell it came from [m]
};

class VoxelPlanes {
 public:
  /// `cell_m` > 0: the finest cell; levels double it until a cell spans `reach_m` (at most 12
  /// levels). A cell needs `min_points` (>= 3) non-collinear points for a plane. Normals point
  /// towards `viewpoint`.
  VoxelPlanes(const std::vector<Eigen::Vector3d>& points, double cell_m, double reach_m, std::size_t min_points,
              const Eigen::Vector3d& viewpoint);
  PlaneMatch Find(const Eigen::Vector3d& p) const;
  /// As Find, from the finest level whose cell's plane holds at least `min_points` points (0: Find).
  PlaneMatch FindWithSupport(const Eigen::Vector3d& p, std::size_t min_points) const;
  std::size_t levels() const { return levels_.size(); }
  /// The planes of the finest level; empty without points.
  const std::vector<CellPlane>& finest() const;
  /// The centroid of every cell of size cell_m (the constructor's) that holds a point, planar or not:
  /// a thinned copy of the target for a nearest-point search far from the solution.
  const std::vector<Eigen::Vector3d>& anchors() const { return anchors_; }
  double cell_m() const { return levels_.empty() ? 0.0 : levels_.front().cell_m; }
  /// The median sigma2 of the finest level's planes [m²]: how thick a target plane is at the
  /// finest cells (noise and sampling); 0 without planes.
  double typical_sigma2() const { return typical_sigma2_; }


 private:
  struct Level {
    double cell_m = 0.0;
    double inv_cell_m = 0.0;  ///< 1 / cell_m: Find divides by none (a division per level per query)
    CellIndex index;
    std::vector<std::uint32_t> plane_of_slot;  ///< index into planes, CellIndex::kNone: none
    std::vector<CellPlane> planes;
  };
  std::vector<Level> levels_;
  std::vector<Eigen::Vector3d> anchors_;
  double typical_sigma2_ = 0.0;
};

}  // namespace facet::registration::detail
