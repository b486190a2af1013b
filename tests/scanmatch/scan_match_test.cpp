#include "facet/scanmatch/scan_match.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "facet/scanmatch/mapping.hpp"
#include "sim_scans.hpp"

namespace facet::scanmatch {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Case {
  MatchMethod method;
  int levels;
};

class PerturbedStarts : public ::testing::TestWithParam<Case> {};

// Seed 001 fig. 2: 10 cm along each axis and 30° off; the scan must come back to its true pose.
TEST_P(PerturbedStarts, ConvergesFrom10cmAnd30deg) {
  const auto scans = test::SimulatedScans(false, 12);
  const LaserScan2D& ref = scans[0];
  const LaserScan2D& query = scans[4];
  const FieldPyramid pyramid =
      BuildFieldPyramid({ToWorld(ToScanPoints(ref), ref.robot_pose)}, {}, GetParam().levels);
  const ScanPoints pts = ToScanPoints(query);
  MatchConfig config;
  config.method = GetParam().method;
  config.max_iterations = GetParam().method == MatchMethod::kGradientAscent ? 100 : 30;
  const Pose2 truth = query.robot_pose;
  for (double sx : {-0.1, 0.1})
    for (double sy : {-0.1, 0.1})
      for (double st : {-30.0, 30.0}) {
        const Pose2 start(truth.x + sx, truth.y + sy, truth.theta + st * kDeg);
        const MatchResult m = MatchScan(pyramid, pts.points_robot, start, config);
        ASSERT_TRUE(m.ok());
        const Pose2 e = truth.Inverse() * m.T_world_robot;
        EXPECT_LT(std::hypot(e.x, e.y), 0.03) << sx << " " << sy << " " << st;
        EXPECT_LT(std::abs(e.theta), 1.0 * kDeg) << sx << " " << sy << " " << st;
        EXPECT_GT(m.score, 0.6);
      }
}

INSTANTIATE_TEST_SUITE_P(Methods, PerturbedStarts,
                         ::testing::Values(Case{MatchMethod::kGradientAscent, 4}, Case{MatchMethod::kLevenbergMarquardt, 4}));

TEST(MatchScan, FinerSingleLevelGaussNewtonFromSmallError) {
  const auto scans = test::SimulatedScans(false, 12);
  LikelihoodFieldConfig fine;
  fine.resolution_m = 0.05;
  const FieldPyramid pyramid = BuildFieldPyramid({ToWorld(ToScanPoints(scans[0]), scans[0].robot_pose)}, fine, 1);
  const Pose2 truth = scans[2].robot_pose;
  const MatchResult m =
      MatchScan(pyramid, ToScanPoints(scans[2]).points_robot, Pose2(truth.x + 0.05, truth.y - 0.04, truth.theta + 0.05));
  const Pose2 e = truth.Inverse() * m.T_world_robot;
  EXPECT_LT(std::hypot(e.x, e.y), 0.02);
  EXPECT_LT(std::abs(e.theta), 0.5 * kDeg);
}

// The field's own bias: matched from the true pose (no prior), simulated room scans 0.4 m apart
// (noise on) land within 1 cm on the sub-cell field; the cell-centre field's mean error is
// several times larger (its optimum lies on the centres of occupied cells).
TEST(MatchScan, SubCellFieldIsUnbiasedFromTheTruePose) {
  const auto scans = test::SimulatedScans(false, 20);
  LikelihoodFieldConfig centre, sub;
  centre.sub_cell = false;
  sub.sub_cell = true;
  double sum = 0.0, sum_centre = 0.0;
  int pairs = 0;
  for (std::size_t i = 0; i + 4 < scans.size(); i += 4, ++pairs) {
    const std::vector<WorldScan> map = {ToWorld(ToScanPoints(scans[i]), scans[i].robot_pose)};
    const auto& q = ToScanPoints(scans[i + 4]).points_robot;
    const Pose2 truth = scans[i + 4].robot_pose;
    const auto error = [&](const LikelihoodFieldConfig& c) {
      const Pose2 e = truth.Inverse() * MatchScan(BuildFieldPyramid(map, c, 4), q, truth).T_world_robot;
      return std::hypot(e.x, e.y);
    };
    const double e = error(sub);
    EXPECT_LT(e, 0.01) << "pair " << i;
    sum += e;
    sum_centre += error(centre);
  }
  EXPECT_LT(sum / pairs, 0.005);
  EXPECT_GT(sum_centre, 3.0 * sum);
}

TEST(MatchScan, DegenerateInputsAreStatuses) {
  const auto scans = test::SimulatedScans(false, 2, true);
  const FieldPyramid pyramid = BuildFieldPyramid({ToWorld(ToScanPoints(scans[0]), scans[0].robot_pose)}, {}, 2);
  EXPECT_EQ(MatchScan(pyramid, {}, Pose2()).status, MatchStatus::kNoPoints);
  EXPECT_EQ(MatchScan(FieldPyramid{}, ToScanPoints(scans[1]).points_robot, Pose2()).status, MatchStatus::kNoField);
  MatchConfig bad;
  bad.max_iterations = 0;
  EXPECT_THROW(MatchScan(pyramid, ToScanPoints(scans[1]).points_robot, Pose2(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace facet::scanmatch
