#pragma once
// The frames of the planes benchmark: simulated ones (always, with ground truth) and real ones
// from ../shared/data when it is there.
#include <cstdint>
#include <string>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::bench {

struct BenchFrame {
  std::size_t index = 0;  ///< position in LoadFrames' list (names dumped files)
  std::string name;    ///< e.g. "sim sr3000 room 176x144", "mOSD test5"
  std::string sensor;  ///< "tof", "kinect" (picks the noise model of noise-aware runs)
  PointCloud cloud;
  /// Ground-truth plane label per point (0 = none), empty when the frame has none. mOSD: the
  /// table only (its labels 1..9 as one region), since box faces are not labelled apart.
  std::vector<std::uint32_t> truth;
  std::size_t min_truth_points = 0;  ///< ground-truth regions smaller than this are not counted
};

/// Simulated frames: SR-3000 176×144 and Kinect 640×480 of the room; `real` adds mOSD,
/// pcl-organized-frames and the CAPE example frame from `shared_dir` where present.
std::vector<BenchFrame> LoadFrames(const std::string& shared_dir, bool real);

}  // namespace facet::bench
