// The MAP motion prior (scan_match.hpp MotionPrior, mapping.hpp MotionNoise) and its use on a
// real log: the prior's weight follows its information, the match reports its own, and on
// seattle loop closure with residual pruning does not make the 10 m error worse.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "facet/io/carmen.hpp"
#include "facet/scanmatch/estimate.hpp"
#include "facet/scanmatch/log_scans.hpp"
#include "facet/scanmatch/scan_match.hpp"
#include "facet/evaluation/trajectory_error.hpp"
#include "facet/sensor/odometry.hpp"
#include "sim_scans.hpp"
#include "support/test_data.hpp"

namespace facet::scanmatch {
namespace {

double Distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

MotionPrior PriorAt(const Pose2& pose, double sigma_m, double sigma_rad) {
  MotionPrior p;
  p.pose = pose;
  p.information.diagonal() << 1.0 / (sigma_m * sigma_m), 1.0 / (sigma_m * sigma_m), 1.0 / (sigma_rad * sigma_rad);
  return p;
}

TEST(MotionPrior, WeightFollowsItsInformation) {
  const auto scans = test::SimulatedScans(false, 12);
  const FieldPyramid pyramid = BuildFieldPyramid({ToWorld(ToScanPoints(scans[0]), scans[0].robot_pose)}, {}, 4);
  const ScanPoints pts = ToScanPoints(scans[4]);
  const Pose2 truth = scans[4].robot_pose;
  const Pose2 start(truth.x + 0.06, truth.y - 0.04, truth.theta + 0.02);
  MatchConfig config;
  config.prior_levels_sigma = 0.0;  // every level in each run: only the weighting differs
  const MatchResult free = MatchScan(pyramid, pts.points_robot, start, config);  // no prior
  const MatchResult tight = MatchScan(pyramid, pts.points_robot, PriorAt(start, 1e-4, 1e-4), config);
  const MatchResult loose = MatchScan(pyramid, pts.points_robot, PriorAt(start, 10.0, 10.0), config);
  const MatchResult mid = MatchScan(pyramid, pts.points_robot, PriorAt(start, 0.01, 0.005), config);
  ASSERT_TRUE(free.ok() && tight.ok() && loose.ok() && mid.ok());
  EXPECT_LT(Distance(free.T_world_robot, truth), 0.04);
  EXPECT_LT(Distance(tight.T_world_robot, start), 0.002);  // a 0.1 mm prior holds the start
  EXPECT_LT(Distance(loose.T_world_robot, free.T_world_robot), 0.002);  // a 10 m prior does nothing
  // In between: the MAP pose lies strictly between the start and the free match.
  const double from_start = Distance(mid.T_world_robot, start), to_free = Distance(mid.T_world_robot, free.T_world_robot);
  EXPECT_GT(from_start, 0.002);
  EXPECT_GT(to_free, 0.002);
  EXPECT_LT(from_start + to_free, Distance(start, free.T_world_robot) + 0.02);
  // The match's own information: positive definite in a room, and the same with or without a prior.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(free.information);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_NEAR((loose.information - free.information).norm() / free.information.norm(), 0.0, 0.05);
  // A full-rank tight prior skips the coarse levels, so it takes fewer iterations than the free match.
  config.prior_levels_sigma = 3.0;
  EXPECT_LT(MatchScan(pyramid, pts.points_robot, PriorAt(start, 0.01, 0.005), config).iterations, free.iterations);
}

TEST(MotionPrior, CorridorMatchIsUninformativeAlongItsAxis) {
  const auto scans = test::FeaturelessCorridorScans(4.0);
  std::vector<WorldScan> map;  // the whole corridor, so that the query sees no wall end
  for (const auto& s : scans) map.push_back(ToWorld(ToScanPoints(s), s.robot_pose));
  const FieldPyramid pyramid = BuildFieldPyramid(map, {}, 4);
  const LaserScan2D& q = scans[scans.size() / 4];
  const MatchResult m = MatchScan(pyramid, ToScanPoints(q).points_robot, PriorAt(q.robot_pose, 0.05, 0.05));
  ASSERT_TRUE(m.ok());
  // The corridor runs along x: across it (y) the match is informative, along it not.
  EXPECT_GT(m.information(1, 1), 100.0 * m.information(0, 0));
}

TEST(MotionPrior, BadInput) {
  const auto scans = test::SimulatedScans(false, 2);
  const FieldPyramid pyramid = BuildFieldPyramid({ToWorld(ToScanPoints(scans[0]), scans[0].robot_pose)}, {}, 2);
  MotionPrior bad;
  bad.information(0, 0) = std::nan("");
  EXPECT_THROW(MatchScan(pyramid, ToScanPoints(scans[1]).points_robot, bad), std::invalid_argument);
  MatchConfig c;
  c.shared_sigma_m = -1.0;
  EXPECT_THROW(Validate(c), std::invalid_argument);
  MappingConfig m;
  m.motion.min_sigma_m = 0.0;
  try {
    Validate(m);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_sigma_m"), std::string::npos) << e.what();
  }
}

/// 10 m relative translation error of `poses` against the log's corrected poses.
double TenMetreError(const std::vector<Pose2>& poses, const LogScans& scans) {
  std::vector<io::StampedPose> est, ref;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    est.push_back({scans.times_s[i], Pose3::FromPose2(poses[i])});
    ref.push_back({scans.times_s[i], Pose3::FromPose2(scans.robot_poses[i])});
  }
  for (const auto& s : evaluation::EvaluateTrajectory(est, ref).segments)
    if (std::abs(s.length_m - 10.0) < 1e-9) return s.translation_mean_m;
  return -1.0;
}

// seattle: loop closure used to raise the 10 m error (0.079 -> 0.217 m) through closures slid
// metres along a corridor; it must not be worse than without, keep no slid closure, and the
// matching (either way) must beat the noisy odometry it starts from.
TEST(MotionPrior, SeattleLoopClosureDoesNotMakeItWorse) {
  FACET_REQUIRE_SHARED(path, "radish-carmen-corrected-2d-laser/data/carmen/seattle-corrected.log.gz");
  const LogScans scans = PrepareLogScans(io::ReadCarmenLog(path));
  std::vector<Pose2> odometry;
  for (const auto& r : sensor::SimulateOdometry(scans.odometry, scans.times_s, {}, 1)) odometry.push_back(r.pose);
  const Pose2 start = scans.robot_poses.front();
  std::vector<Pose2> dead(odometry.size(), start);
  for (std::size_t i = 1; i < dead.size(); ++i) dead[i] = dead[i - 1] * (odometry[i - 1].Inverse() * odometry[i]);
  const EstimateResult with = EstimatePoses(scans.scans, odometry, start, {}, {}, true);
  const double odo = TenMetreError(dead, scans), without = TenMetreError(with.mapping.poses, scans),
               closed = TenMetreError(with.poses, scans);
  std::cout << "[ seattle ] 10 m error: odometry " << odo << " m, matching " << without << " m, + loop closure "
            << closed << " m (" << with.loops.closures.size() << " closures kept, " << with.loops.rejected_residual
            << " dropped by their residual)\n";
  ASSERT_GT(odo, 0.0);
  EXPECT_LT(without, odo);
  EXPECT_LE(closed, without);
  EXPECT_GE(with.loops.closures.size(), 10u);
  // Every kept closure is a true one: within 0.5 m of the reference's relative pose (seattle's
  // slid closures were 0.7–4.7 m off). They used to be caught by residual pruning after they
  // had bent the graph; the ambiguity (3b) and confirmation (5) checks now refuse them first.
  double worst = 0.0;
  for (const LoopEdge& e : with.loops.closures) {
    const Pose2 err = (scans.robot_poses[e.from].Inverse() * scans.robot_poses[e.to]).Inverse() * e.T_from_to;
    worst = std::max(worst, std::hypot(err.x, err.y));
  }
  std::cout << "[ seattle ] worst kept closure " << worst << " m off the reference; refused: ambiguous "
            << with.loops.rejected_ambiguous << ", unconfirmed " << with.loops.rejected_unconfirmed << "\n";
  EXPECT_LT(worst, 0.5);
  EXPECT_GE(with.loops.rejected_residual + with.loops.rejected_ambiguous + with.loops.rejected_unconfirmed, 1u);
  EXPECT_TRUE(with.loops.converged) << with.loops.reason;
}

}  // namespace
}  // namespace facet::scanmatch
