#include "facet/scanmatch/loop_closure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "facet/scanmatch/mapping.hpp"
#include "facet/sensor/odometry.hpp"
#include "sim_scans.hpp"

namespace facet::scanmatch {
namespace {

struct Sequence {
  std::vector<ScanPoints> scans;
  std::vector<Pose2> truth;
  std::vector<double> times;
};

Sequence Prepare(const std::vector<LaserScan2D>& raw) {
  Sequence s;
  for (const LaserScan2D& r : raw) {
    s.scans.push_back(ToScanPoints(r));
    s.truth.push_back(r.robot_pose);
    s.times.push_back(r.timestamp_s);
  }
  return s;
}

double PositionError(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The acceptance test: a simulated corridor with a loop, mapped on noisy odometry (the
// simulator's noise model at 3×): the incremental end pose drifts; after loop closure it is
// within 5 cm of the truth.
TEST(CloseLoops, SimulatedLoopEndsWithin5cm) {
  const Sequence s = Prepare(test::LoopCorridorScans(1.15));
  sensor::OdometryNoiseConfig noise;
  noise.translation_sigma_per_m *= 3.0;
  noise.rotation_sigma_rad_per_m *= 3.0;
  noise.rotation_sigma_per_rad *= 3.0;
  std::vector<Pose2> odometry;
  for (const auto& r : sensor::SimulateOdometry(s.truth, s.times, noise, 5)) odometry.push_back(r.pose);
  const MappingResult incremental = MapIncrementally(s.scans, odometry, s.truth.front());
  const LoopClosureResult closed = CloseLoops(s.scans, incremental.poses);
  const double without = PositionError(incremental.poses.back(), s.truth.back());
  const double with = PositionError(closed.poses.back(), s.truth.back());
  std::cout << "[ loop ] " << s.scans.size() << " scans, final drift without loop closure " << without
            << " m, with " << with << " m (" << closed.closures.size() << " closures of " << closed.attempts
            << " attempts, " << closed.optimizations << " optimizations)\n";
  EXPECT_GE(closed.closures.size(), 3u);
  EXPECT_TRUE(closed.converged) << closed.reason;
  EXPECT_LE(with, 0.05);
  EXPECT_LT(with, without);
  EXPECT_LT(std::abs(WrapAngle(closed.poses.back().theta - s.truth.back().theta)), 0.01);
  // Every accepted closure agrees with the truth.
  for (const LoopEdge& e : closed.closures) {
    const Pose2 true_rel = s.truth[e.from].Inverse() * s.truth[e.to];
    const Pose2 err = true_rel.Inverse() * e.T_from_to;
    EXPECT_LT(std::hypot(err.x, err.y), 0.05) << e.from << " -> " << e.to;
  }
}

// Dead-reckoned odometry alone (drift of decimetres) is pulled back as well.
TEST(CloseLoops, CorrectsOdometryAlone) {
  const Sequence s = Prepare(test::LoopCorridorScans(1.15));
  sensor::OdometryNoiseConfig noise;
  std::vector<Pose2> odometry;
  for (const auto& r : sensor::SimulateOdometry(s.truth, s.times, noise, 9)) odometry.push_back(r.pose);
  const LoopClosureResult closed = CloseLoops(s.scans, odometry);
  const double without = PositionError(odometry.back(), s.truth.back());
  const double with = PositionError(closed.poses.back(), s.truth.back());
  std::cout << "[ odometry ] final drift without " << without << " m, with " << with << " m\n";
  EXPECT_GE(closed.closures.size(), 1u);
  EXPECT_LT(with, 0.5 * without);
}

// Out along two featureless walls and back, with the return leg's estimate 0.4 m off along the
// corridor: matches there are free along x, so the uniqueness check must refuse them all.
TEST(CloseLoops, RefusesDegenerateCorridorMatches) {
  const Sequence s = Prepare(test::FeaturelessCorridorScans(12.0));
  std::vector<Pose2> poses = s.truth;
  const std::size_t half = poses.size() / 2;
  for (std::size_t i = half; i < poses.size(); ++i) poses[i].x += 0.4 * double(i - half) / double(poses.size() - half);
  const LoopClosureResult closed = CloseLoops(s.scans, poses);
  EXPECT_GE(closed.attempts, 1u);
  EXPECT_EQ(closed.closures.size(), 0u);
  EXPECT_GE(closed.rejected_unique, 1u);
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(closed.poses[i].x, poses[i].x);
}

TEST(CloseLoops, BadInput) {
  const Sequence s = Prepare(test::LoopCorridorScans(0.05));
  EXPECT_THROW(CloseLoops(s.scans, {Pose2()}), std::invalid_argument);
  LoopClosureConfig bad;
  bad.min_score = 2.0;
  try {
    CloseLoops(s.scans, s.truth, bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_score"), std::string::npos) << e.what();
  }
  // Scans without points: nothing to match, the poses come back unchanged.
  std::vector<ScanPoints> empty(s.scans.size());
  const LoopClosureResult r = CloseLoops(empty, s.truth);
  EXPECT_EQ(r.attempts, 0u);
  EXPECT_EQ(r.poses.size(), s.truth.size());
  EXPECT_EQ(r.poses.back().x, s.truth.back().x);
  EXPECT_TRUE(CloseLoops({}, {}).poses.empty());
}

}  // namespace
}  // namespace facet::scanmatch
