// Multi-scan consistency on a simulated SR-3000 walk through the room that goes 0.7 m forward and
// comes back to its start (15 frames): odometry that drifts (the ICP results with 1 cm and 0.5° of
// bias added per step, as wheel odometry would), loop closures found by ICP between frames whose
// estimated poses are close, and the pose graph.
#include <gtest/gtest.h>

#include "facet/registration/loop_closure.hpp"
#include "facet/registration/pose_graph.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::registration {
namespace {

double Ate(const std::vector<Pose3>& a, const std::vector<Pose3>& b) {
  double sq = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sq += std::pow(TranslationDistanceBetween(a[i], b[i]), 2);
  return std::sqrt(sq / static_cast<double>(a.size()));
}

TEST(GlobalConsistency, LoopClosuresPullADriftingWalkBack) {
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const auto path = sensor::RoomPath(room, 8);
  std::vector<Pose3> truth;
  for (std::size_t k = 0; k < 8; ++k) truth.push_back(sensor::CameraPose(path[k]));
  for (std::size_t k = 7; k-- > 0;) truth.push_back(sensor::CameraPose(path[k]));
  std::vector<PointCloud> frames;
  for (std::size_t k = 0; k < truth.size(); ++k)
    frames.push_back(sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), truth[k], sensor::FrameSeed(3, k)));

  IcpConfig icp;
  icp.max_source_points = 4000;  // speed
  const Pose3 bias(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d::UnitY())),
                   Eigen::Vector3d(0.01, 0.0, 0.0));
  std::vector<PoseGraphEdge> edges;
  std::vector<Pose3> odometry{truth[0]};
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const IcpResult r = AlignIcp(frames[i], frames[i - 1], Pose3(), icp);
    ASSERT_TRUE(r.converged) << i << ": " << r.reason;
    const Pose3 drifting = r.T_target_source * bias;
    edges.push_back({i - 1, i, drifting, 1.0});
    odometry.push_back(odometry.back() * drifting);
  }
  const double before = Ate(odometry, truth);
  ASSERT_GT(before, 0.03) << "the odometry must drift for the test to mean anything";

  LoopClosureConfig lc;
  lc.icp = icp;
  lc.max_per_frame = 1;
  const std::vector<PoseGraphEdge> closures = FindLoopClosures(frames, odometry, lc);
  ASSERT_FALSE(closures.empty());
  bool closes_the_loop = false;
  for (const PoseGraphEdge& e : closures) {
    // Every accepted closure agrees with the truth (they are ICP results, not the drifting chain).
    EXPECT_LT(TranslationDistanceBetween(e.T_from_to, truth[e.from].Inverse() * truth[e.to]), 0.01)
        << e.from << " -> " << e.to;
    closes_the_loop |= e.to == truth.size() - 1 && e.from <= 1;
  }
  EXPECT_TRUE(closes_the_loop) << "the last frame (back at the start) must match one of the first";
  edges.insert(edges.end(), closures.begin(), closures.end());
  // The closures are exact ICP results and the odometry edges carry the bias: weight them so.
  PoseGraphConfig graph;
  for (std::size_t k = frames.size() - 1; k < edges.size(); ++k) edges[k].weight = 100.0;
  const PoseGraphResult r = OptimizePoseGraph(odometry, edges, graph);
  ASSERT_EQ(r.status, PoseGraphStatus::kConverged) << r.reason;
  const double after = Ate(r.poses, truth);
  RecordProperty("ate_before_mm", static_cast<int>(1000 * before));
  RecordProperty("ate_after_mm", static_cast<int>(1000 * after));
  RecordProperty("closures", static_cast<int>(closures.size()));
  EXPECT_LT(after, before / 3.0) << "before " << before << " m";
}

TEST(GlobalConsistency, RejectsMismatchedInput) {
  EXPECT_THROW(FindLoopClosures({PointCloud{}}, {}), std::invalid_argument);
  LoopClosureConfig c;
  c.min_gap = 1;
  EXPECT_THROW(Validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace facet::registration
