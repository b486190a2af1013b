#include "facet/scanmatch/trajectory_error.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "facet/scanmatch/log_scans.hpp"

namespace facet::scanmatch {
namespace {

/// A 20 m straight line, one pose every 0.5 m, stamps 0, 1, 2, ...
std::vector<io::StampedPose> Line() {
  std::vector<io::StampedPose> t;
  for (int i = 0; i <= 40; ++i) t.push_back({double(i), Pose3::FromPose2(Pose2(0.5 * i, 0.0, 0.0))});
  return t;
}

TEST(TrajectoryError, RigidlyMovedCopyHasNoError) {
  const auto ref = Line();
  auto est = ref;
  const Pose3 offset = Pose3::FromPose2(Pose2(3.0, -2.0, 0.7));
  for (auto& p : est) p.pose = offset * p.pose;
  const TrajectoryError e = EvaluateTrajectory(est, ref);
  ASSERT_EQ(e.status, TrajectoryErrorStatus::kOk);
  EXPECT_TRUE(e.by_index);
  EXPECT_NEAR(e.ate_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(e.reference_length_m, 20.0, 1e-9);
  ASSERT_EQ(e.segments.size(), 2u);
  EXPECT_EQ(e.segments[0].pairs, 39u);  // i = 0..38 reach i + 2
  EXPECT_EQ(e.segments[1].pairs, 21u);  // i = 0..20 reach i + 20
  EXPECT_NEAR(e.segments[0].translation_mean_m, 0.0, 1e-9);
  EXPECT_NEAR(e.segments[1].rotation_mean_deg, 0.0, 1e-6);
}

TEST(TrajectoryError, ScaledStepsGiveTheirRelativeError) {
  const auto ref = Line();
  auto est = ref;
  for (auto& p : est) p.pose.translation.x() *= 1.1;  // 10 % too long steps
  const TrajectoryError e = EvaluateTrajectory(est, ref);
  EXPECT_NEAR(e.segments[0].translation_mean_m, 0.1, 1e-9);
  EXPECT_NEAR(e.segments[1].translation_mean_m, 1.0, 1e-9);
  EXPECT_GT(e.ate_rmse_m, 0.1);
}

TEST(TrajectoryError, AssociatesByTimeAndReportsTooFewMatches) {
  const auto ref = Line();
  std::vector<io::StampedPose> est;
  for (int i = 0; i <= 40; i += 2) est.push_back({double(i) + 0.004, ref[std::size_t(i)].pose});
  const TrajectoryError e = EvaluateTrajectory(est, ref);
  EXPECT_FALSE(e.by_index);
  EXPECT_EQ(e.matched, 21u);
  EXPECT_NEAR(e.ate_rmse_m, 0.0, 1e-9);
  const std::vector<io::StampedPose> late{{100.0, Pose3()}, {101.0, Pose3()}};
  EXPECT_EQ(EvaluateTrajectory(late, ref).status, TrajectoryErrorStatus::kTooFewMatches);
  TrajectoryErrorConfig bad;
  bad.segment_lengths_m = {0.0};
  EXPECT_THROW(EvaluateTrajectory(est, ref, bad), std::invalid_argument);
}

TEST(LogScans, DropsNoReturnsNanAndSkipsTimeGoingBack) {
  io::CarmenLog log;
  LaserScan2D s;
  s.angle_min_rad = -1.0;
  s.angle_increment_rad = 0.5;
  s.max_range_m = 50.0;
  s.ranges_m = {1.0f, std::nanf(""), 50.0f, 0.0f, 2.0f};
  s.timestamp_s = 1.0;
  log.scans.push_back(s);
  s.timestamp_s = 0.5;  // back in time
  log.scans.push_back(s);
  s.timestamp_s = 2.0;
  s.ranges_m.clear();  // zero-length scan
  log.scans.push_back(s);
  const LogScans out = PrepareLogScans(log);
  ASSERT_EQ(out.scans.size(), 2u);
  EXPECT_EQ(out.skipped_backwards, 1u);
  EXPECT_EQ(out.empty_scans, 1u);
  EXPECT_EQ(out.dropped_no_return, 1u);
  EXPECT_EQ(out.dropped_invalid, 2u);
  ASSERT_EQ(out.scans[0].points_robot.size(), 2u);
  EXPECT_NEAR(out.scans[0].points_robot[0].norm(), 1.0, 1e-6);
  EXPECT_EQ(out.times_s, (std::vector<double>{1.0, 2.0}));
}

}  // namespace
}  // namespace facet::scanmatch
