#include "facet/evaluation/trajectory_error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace facet::evaluation {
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

TEST(TrajectoryError, WithoutAlignmentAnOffsetIsAnError) {
  const auto ref = Line();
  auto est = ref;
  const Pose3 offset = Pose3::FromPose2(Pose2(0.3, 0.0, 0.1));
  for (auto& p : est) p.pose = offset * p.pose;
  TrajectoryErrorConfig config;
  config.alignment = TrajectoryAlignment::kNone;
  const TrajectoryError e = EvaluateTrajectory(est, ref, config);
  ASSERT_EQ(e.status, TrajectoryErrorStatus::kOk);
  EXPECT_GT(e.ate_rmse_m, 0.3);  // the offset, plus the rotation swinging the far poses
  EXPECT_NEAR(e.rotation_max_deg, 0.1 * 180.0 / M_PI, 1e-6);
  EXPECT_NEAR(e.rotation_rmse_deg, 0.1 * 180.0 / M_PI, 1e-6);
  // The rigid alignment removes both.
  const TrajectoryError aligned = EvaluateTrajectory(est, ref);
  EXPECT_NEAR(aligned.ate_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(aligned.rotation_max_deg, 0.0, 1e-6);
}

TEST(TrajectoryError, ByIndexIgnoresStampsButNeedsEqualLengths) {
  const auto ref = Line();
  auto est = ref;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].time_s = 1000.0 + double(i);  // unrelated stamps
  TrajectoryErrorConfig config;
  config.association = TrajectoryAssociation::kIndex;
  const TrajectoryError e = EvaluateTrajectory(est, ref, config);
  ASSERT_EQ(e.status, TrajectoryErrorStatus::kOk);
  EXPECT_TRUE(e.by_index);
  EXPECT_EQ(e.matched, ref.size());
  EXPECT_EQ(EvaluateTrajectory(est, ref).status, TrajectoryErrorStatus::kTooFewMatches);  // by time: none
  est.pop_back();
  EXPECT_EQ(EvaluateTrajectory(est, ref, config).status, TrajectoryErrorStatus::kLengthMismatch);
}

}  // namespace
}  // namespace facet::evaluation
