#include "facet/io/carmen.hpp"

namespace facet::io {

std::vector<StampedPose> ReferenceFromCarmen(const CarmenLog& log) {
  std::vector<StampedPose> out;
  out.reserve(log.scans.size());
  for (const auto& s : log.scans) out.push_back({s.timestamp_s, Pose3::FromPose2(s.robot_pose)});
  return out;
}

}  // namespace facet::io
