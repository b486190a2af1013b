// The pose graph on a synthetic loop: biased odometry drifts; one loop closure pulls the chain
// back; bad edges are refused with a reason.
#include "facet/registration/pose_graph.hpp"

#include <gtest/gtest.h>

#include <random>

namespace facet::registration {
namespace {

// 24 poses on a circle of radius 2 m, each turned 15° about z from the last.
std::vector<Pose3> Circle() {
  std::vector<Pose3> poses;
  for (int i = 0; i < 24; ++i) {
    const double a = i * M_PI / 12.0;
    poses.emplace_back(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())),
                       Eigen::Vector3d(2.0 * std::cos(a), 2.0 * std::sin(a), 0.0));
  }
  return poses;
}

double MaxError(const std::vector<Pose3>& a, const std::vector<Pose3>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, TranslationDistanceBetween(a[i], b[i]));
  return worst;
}

TEST(PoseGraph, ALoopClosureRemovesTheDriftOfBiasedOdometry) {
  const std::vector<Pose3> truth = Circle();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Pose3 bias(Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(0.01, 0, 0));
  std::vector<PoseGraphEdge> edges;
  std::vector<Pose3> chained{truth[0]};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    Pose3 m = truth[i - 1].Inverse() * truth[i] * bias;
    m.translation += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    edges.push_back({i - 1, i, m, 1.0});
    chained.push_back(chained.back() * m);
  }
  const double before = MaxError(chained, truth);
  ASSERT_GT(before, 0.3) << "the odometry must drift for the test to mean anything";
  edges.push_back({truth.size() - 1, 0, truth.back().Inverse() * truth[0], 1.0});  // back at the start
  const PoseGraphResult r = OptimizePoseGraph(chained, edges);
  ASSERT_EQ(r.status, PoseGraphStatus::kConverged) << r.reason;
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_LT(MaxError(r.poses, truth), before / 5.0);
  EXPECT_LT(TranslationDistanceBetween(r.poses[0], truth[0]), 1e-12) << "pose 0 is held fixed";
}

TEST(PoseGraph, ConsistentEdgesLeaveThePosesAlone) {
  const std::vector<Pose3> truth = Circle();
  std::vector<PoseGraphEdge> edges;
  for (std::size_t i = 1; i < truth.size(); ++i) edges.push_back({i - 1, i, truth[i - 1].Inverse() * truth[i], 1.0});
  const PoseGraphResult r = OptimizePoseGraph(truth, edges);
  EXPECT_EQ(r.status, PoseGraphStatus::kConverged) << r.reason;
  EXPECT_LT(MaxError(r.poses, truth), 1e-6);
}

TEST(PoseGraph, BadEdgesAndConfigAreRefused) {
  const std::vector<Pose3> poses = Circle();
  EXPECT_EQ(OptimizePoseGraph(poses, {{0, 99, Pose3(), 1.0}}).status, PoseGraphStatus::kInvalidInput);
  EXPECT_EQ(OptimizePoseGraph(poses, {{3, 3, Pose3(), 1.0}}).status, PoseGraphStatus::kInvalidInput);
  Pose3 nan;
  nan.translation.x() = std::numeric_limits<double>::quiet_NaN();
  const PoseGraphResult r = OptimizePoseGraph(poses, {{0, 1, nan, 1.0}});
  EXPECT_EQ(r.status, PoseGraphStatus::kInvalidInput);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_EQ(OptimizePoseGraph(poses, {{0, 1, Pose3(), 0.0}}).status, PoseGraphStatus::kInvalidInput);
  PoseGraphConfig c;
  c.translation_sigma_m = 0.0;
  EXPECT_THROW(Validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace facet::registration
