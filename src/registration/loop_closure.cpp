#include "facet/registration/loop_closure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace facet::registration {

void Validate(const LoopClosureConfig& c) {
  auto fail = [](const char* field, const std::string& want, double got) {
    throw std::invalid_argument(std::string("LoopClosureConfig.") + field + " must be " + want + ", got " +
                                std::to_string(got));
  };
  if (!(c.max_distance_m > 0.0) || !std::isfinite(c.max_distance_m)) fail("max_distance_m", "finite and > 0", c.max_distance_m);
  if (!(c.max_angle_deg > 0.0 && c.max_angle_deg <= 180.0)) fail("max_angle_deg", "in (0, 180]", c.max_angle_deg);
  if (c.min_gap < 2) fail("min_gap", ">= 2", static_cast<double>(c.min_gap));
  if (c.max_per_frame < 1) fail("max_per_frame", ">= 1", static_cast<double>(c.max_per_frame));
  if (!(c.min_overlap > 0.0 && c.min_overlap <= 1.0)) fail("min_overlap", "in (0, 1]", c.min_overlap);
  Validate(c.icp);
}

std::vector<PoseGraphEdge> FindLoopClosures(const std::vector<PointCloud>& frames, const std::vector<Pose3>& poses,
                                            const LoopClosureConfig& config) {
  Validate(config);
  if (frames.size() != poses.size())
    throw std::invalid_argument("FindLoopClosures: " + std::to_string(frames.size()) + " frames but " +
                                std::to_string(poses.size()) + " poses");
  const double max_angle = config.max_angle_deg * 3.14159265358979323846 / 180.0;
  std::vector<PoseGraphEdge> edges;
  for (std::size_t i = config.min_gap; i < frames.size(); ++i) {
    std::vector<std::pair<double, std::size_t>> candidates;  // (distance, j)
    for (std::size_t j = 0; j + config.min_gap <= i; ++j) {
      const double d = TranslationDistanceBetween(poses[i], poses[j]);
      if (d <= config.max_distance_m && RotationAngleBetween(poses[i], poses[j]) <= max_angle) candidates.emplace_back(d, j);
    }
    std::sort(candidates.begin(), candidates.end());
    if (candidates.size() > config.max_per_frame) candidates.resize(config.max_per_frame);
    for (const auto& [d, j] : candidates) {
      const IcpResult r = AlignIcp(frames[i], frames[j], poses[j].Inverse() * poses[i], config.icp);
      if (r.converged && r.overlap >= config.min_overlap) edges.push_back({j, i, r.T_target_source, 1.0});
    }
  }
  return edges;
}

}  // namespace facet::registration
