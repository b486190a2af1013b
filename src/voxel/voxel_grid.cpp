// The sparse global voxel space: point counts keyed by packed voxel indices.
#include "facet/voxel/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace facet::voxel {
namespace {
constexpr std::int64_t kBias = std::int64_t{1} << 20;  // 21 bits per axis: [-2^20, 2^20)
constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;

std::uint64_t Pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kBias) << 42) | (static_cast<std::uint64_t>(y + kBias) << 21) |
         static_cast<std::uint64_t>(z + kBias);
}
VoxelKey Unpack(std::uint64_t k) {
  auto axis = [](std::uint64_t bits) {
    return static_cast<std::int32_t>(static_cast<std::int64_t>(bits) - kBias);
  };
  return {axis((k >> 42) & kMask), axis((k >> 21) & kMask), axis(k & kMask)};
}
}  // namespace

const char* ToString(InsertStatus status) {
  switch (status) {
    case InsertStatus::kOk:
      return "ok";
    case InsertStatus::kBadPose:
      return "bad_pose";
    case InsertStatus::kFull:
      return "full";
    case InsertStatus::kEmpty:
      return "empty";
  }
  return "unknown";
}

void Validate(const VoxelGridConfig& c) {
  if (!(c.voxel_size_m >= 0.001 && c.voxel_size_m <= 100))
    throw std::invalid_argument("VoxelGridConfig.voxel_size_m = " + std::to_string(c.voxel_size_m) +
                                " must be in [0.001, 100]");
  if (c.max_voxels < 1) throw std::invalid_argument("VoxelGridConfig.max_voxels = 0 must be >= 1");
}

bool IsUsablePose(const Pose3& p) {
  const Eigen::Vector4d q = p.rotation.coeffs();
  return q.allFinite() && p.translation.allFinite() && std::abs(q.norm() - 1.0) < 1e-6;
}

VoxelGrid::VoxelGrid(const VoxelGridConfig& config) : config_(config) { Validate(config_); }

VoxelKey VoxelGrid::KeyOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d f = (p / config_.voxel_size_m).array().floor();
  return {static_cast<std::int32_t>(f.x()), static_cast<std::int32_t>(f.y()),
          static_cast<std::int32_t>(f.z())};
}

Eigen::Vector3d VoxelGrid::Center(const VoxelKey& k) const {
  return (Eigen::Vector3d(k.x, k.y, k.z) + Eigen::Vector3d::Constant(0.5)) * config_.voxel_size_m;
}

bool VoxelGrid::Add(const Eigen::Vector3d& p, InsertResult& r, LastVoxel& last) {
  if (!p.allFinite()) return true;
  const Eigen::Vector3d f = (p / config_.voxel_size_m).array().floor();
  if ((f.array().abs() >= static_cast<double>(kBias)).any()) {
    ++r.out_of_range;
    return true;
  }
  const std::uint64_t key = Pack(static_cast<std::int64_t>(f.x()), static_cast<std::int64_t>(f.y()),
                                 static_cast<std::int64_t>(f.z()));
  if (last.count != nullptr && last.key == key) {
    ++*last.count;
    ++r.inserted;
    return true;
  }
  auto it = counts_.find(key);
  if (it == counts_.end()) {
    if (counts_.size() >= config_.max_voxels) {
      r.status = InsertStatus::kFull;
      return false;
    }
    it = counts_.emplace(key, 1u).first;
    ++r.new_voxels;
  } else {
    ++it->second;
  }
  last = {key, &it->second};
  ++r.inserted;
  return true;
}

InsertResult VoxelGrid::Insert(const PointCloud& cloud, const Pose3& T_world_sensor) {
  InsertResult r;
  if (!IsUsablePose(T_world_sensor)) {
    r.status = InsertStatus::kBadPose;
    return r;
  }
  const Eigen::Matrix3d R = T_world_sensor.rotation.toRotationMatrix();
  LastVoxel last;
  for (const Eigen::Vector3f& p : cloud.points)
    if (p.allFinite() && !Add(R * p.cast<double>() + T_world_sensor.translation, r, last)) break;
  if (r.status == InsertStatus::kOk && r.inserted == 0 && r.out_of_range == 0)
    r.status = InsertStatus::kEmpty;
  return r;
}

InsertResult VoxelGrid::InsertWorld(const std::vector<Eigen::Vector3f>& points) {
  InsertResult r;
  LastVoxel last;
  for (const Eigen::Vector3f& p : points)
    if (!Add(p.cast<double>(), r, last)) break;
  if (r.status == InsertStatus::kOk && r.inserted == 0 && r.out_of_range == 0)
    r.status = InsertStatus::kEmpty;
  return r;
}

std::uint32_t VoxelGrid::Count(const VoxelKey& k) const {
  if (std::abs(std::int64_t{k.x}) >= kBias || std::abs(std::int64_t{k.y}) >= kBias ||
      std::abs(std::int64_t{k.z}) >= kBias)
    return 0;
  const auto it = counts_.find(Pack(k.x, k.y, k.z));
  return it == counts_.end() ? 0 : it->second;
}

std::vector<VoxelKey> VoxelGrid::Occupied(std::uint32_t min_points) const {
  std::vector<VoxelKey> keys;
  keys.reserve(counts_.size());
  for (const auto& [key, count] : counts_)
    if (count >= min_points) keys.push_back(Unpack(key));
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace facet::voxel
