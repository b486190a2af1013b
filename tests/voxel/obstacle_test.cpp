// Obstacle recognition (seed 004 §3.5) on synthetic plant rows in the robot's level frame.
#include "facet/voxel/obstacle.hpp"

#include <gtest/gtest.h>

#include <random>

namespace facet::voxel {
namespace {

// A row of plant points along x in [0.2, 0.9] at lateral offset y_centre ± half_width.
void AddRow(std::vector<Eigen::Vector3f>& p, double y_centre, double half_width, std::uint64_t seed,
            int n = 300) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(0.2, 0.9), y(-half_width, half_width), z(-0.6, -0.3);
  for (int i = 0; i < n; ++i) p.emplace_back(x(rng), y_centre + y(rng), z(rng));
}

TEST(Obstacle, TwoClearRowsGoStraightAndAnIntrudingRowIsAvoided) {
  std::vector<Eigen::Vector3f> clear;
  AddRow(clear, 0.45, 0.1, 1);
  AddRow(clear, -0.45, 0.1, 2);
  const ObstacleDecision d = DecideSteering(clear);
  EXPECT_EQ(d.status, ObstacleStatus::kOk);
  EXPECT_EQ(d.steering, Steering::kStraight);
  EXPECT_GT(d.silhouette, 0.7);
  EXPECT_GT(d.clusters[0].centroid.y(), 0.3);  // [0] is the left row
  EXPECT_NEAR(d.clusters[0].width_m(), 0.2, 0.02);
  EXPECT_NEAR(d.clusters[0].height_m(), 0.3, 0.02);

  std::vector<Eigen::Vector3f> left_in;
  AddRow(left_in, 0.3, 0.1, 3);  // reaches y = 0.2 < 0.25
  AddRow(left_in, -0.45, 0.1, 4);
  EXPECT_EQ(DecideSteering(left_in).steering, Steering::kRight);
  std::vector<Eigen::Vector3f> right_in;
  AddRow(right_in, 0.45, 0.1, 5);
  AddRow(right_in, -0.3, 0.1, 6);
  EXPECT_EQ(DecideSteering(right_in).steering, Steering::kLeft);
  std::vector<Eigen::Vector3f> both;
  AddRow(both, 0.3, 0.1, 7);
  AddRow(both, -0.3, 0.1, 8);
  EXPECT_EQ(DecideSteering(both).steering, Steering::kStop);
}

TEST(Obstacle, OneRowSplitInTwoIsOneObstacleOnItsSide) {
  std::vector<Eigen::Vector3f> one;
  AddRow(one, 0.3, 0.1, 9);
  const ObstacleDecision d = DecideSteering(one);
  EXPECT_EQ(d.status, ObstacleStatus::kOneSided);
  EXPECT_EQ(d.steering, Steering::kRight);
}

TEST(Obstacle, AnUntrustworthySplitWithPointsAheadSaysStop) {
  // One blob straddling the centre line: k-means still returns two clusters.
  std::vector<Eigen::Vector3f> blob;
  AddRow(blob, 0.0, 0.3, 10);
  const ObstacleDecision d = DecideSteering(blob);
  EXPECT_EQ(d.status, ObstacleStatus::kUntrusted);
  EXPECT_FALSE(d.trusted());
  EXPECT_LT(d.silhouette, 0.5);
  EXPECT_EQ(d.steering, Steering::kStop);
  // Too few points to cluster, some ahead: stop; none at all: straight; NaN points ignored.
  std::vector<Eigen::Vector3f> few{{0.5f, 0.0f, -0.4f}, {0.5f, 0.1f, -0.4f}};
  EXPECT_EQ(DecideSteering(few).status, ObstacleStatus::kFewPoints);
  EXPECT_EQ(DecideSteering(few).steering, Steering::kStop);
  const ObstacleDecision none = DecideSteering({{NAN, 0.f, 0.f}});
  EXPECT_EQ(none.status, ObstacleStatus::kNoPoints);
  EXPECT_EQ(none.steering, Steering::kStraight);
  ObstacleConfig bad;
  bad.half_width_m = 0;
  EXPECT_THROW(DecideSteering(few, bad), std::invalid_argument);
}

}  // namespace
}  // namespace facet::voxel
