// Seed 002 §4: classification scores on voxels (majority class per cube).
#include "facet/classify/voxel_votes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "facet/classify/label_map.hpp"

namespace facet::classify {
namespace {

constexpr double kMaxVoxelIndex = 1099511627776.0;  // 2^40: keys stay exact in int64

/// The class with the most votes (ties: the lower id), over ids first..kClassCount.
std::uint32_t Majority(const std::array<std::uint32_t, kClassCount + 1>& votes, std::uint32_t first) {
  std::uint32_t best = first;
  for (std::uint32_t c = first + 1; c <= kClassCount; ++c)
    if (votes[c] > votes[best]) best = c;
  return best;
}

}  // namespace

VoxelVotes VoteInVoxels(const PointCloud& cloud, const std::vector<std::uint32_t>& predicted,
                        const std::vector<std::uint32_t>& truth, double voxel_m) {
  if (!(voxel_m > 0) || !std::isfinite(voxel_m))
    throw std::invalid_argument("VoteInVoxels: voxel_m = " + std::to_string(voxel_m) + ": must be > 0 and finite");
  if (predicted.size() != cloud.size() || truth.size() != cloud.size())
    throw std::invalid_argument("VoteInVoxels: " + std::to_string(predicted.size()) + " predictions and " +
                                std::to_string(truth.size()) + " true classes for " +
                                std::to_string(cloud.size()) + " points");
  struct Entry {
    std::array<std::int64_t, 3> key;
    std::uint32_t point;
  };
  VoxelVotes out;
  std::vector<Entry> entries;
  entries.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (truth[i] < 1 || truth[i] > kClassCount) continue;
    if (predicted[i] > kClassCount)
      throw std::invalid_argument("VoteInVoxels: point " + std::to_string(i) + " has class " +
                                  std::to_string(predicted[i]) + " (expected 0..3)");
    Entry e{{}, static_cast<std::uint32_t>(i)};
    bool inside = cloud.IsValid(i);
    for (int a = 0; a < 3 && inside; ++a) {
      const double v = std::floor(static_cast<double>(cloud.points[i][a]) / voxel_m);
      inside = std::abs(v) < kMaxVoxelIndex;
      e.key[static_cast<std::size_t>(a)] = inside ? static_cast<std::int64_t>(v) : 0;
    }
    if (inside) {
      entries.push_back(e);
    } else {
      ++out.skipped_points;
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.key != b.key ? a.key < b.key : a.point < b.point; });
  for (std::size_t begin = 0; begin < entries.size();) {
    std::size_t end = begin;
    std::array<std::uint32_t, kClassCount + 1> p{}, t{};
    for (; end < entries.size() && entries[end].key == entries[begin].key; ++end) {
      ++p[predicted[entries[end].point]];
      ++t[truth[entries[end].point]];
    }
    out.predicted.push_back(Majority(p, 0));
    out.truth.push_back(Majority(t, 1));
    begin = end;
  }
  return out;
}

}  // namespace facet::classify
