// Horn's closed-form absolute orientation: exact recovery, weights, and the collinear case.
#include "facet/registration/horn.hpp"

#include <gtest/gtest.h>

#include <random>

namespace facet::registration {
namespace {

Pose3 SomePose() {
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized())),
               Eigen::Vector3d(0.3, -1.2, 2.5));
}

TEST(Horn, RecoversAKnownTransformExactly) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Eigen::Vector3d> p, q;
  const Pose3 T = SomePose();
  for (int i = 0; i < 50; ++i) {
    p.emplace_back(u(rng), u(rng), u(rng));
    q.push_back(T * p.back());
  }
  const HornResult h = HornAlign(p, q);
  ASSERT_TRUE(h.valid);
  EXPECT_LT(RotationAngleBetween(h.T_target_source, T), 1e-9);
  EXPECT_LT(TranslationDistanceBetween(h.T_target_source, T), 1e-9);
  EXPECT_LT(h.rmse_m, 1e-9);
  EXPECT_GT(h.eigen_gap, 0.1);
}

TEST(Horn, ZeroWeightsIgnoreOutliers) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Eigen::Vector3d> p, q;
  std::vector<double> w;
  const Pose3 T = SomePose();
  for (int i = 0; i < 40; ++i) {
    p.emplace_back(u(rng), u(rng), u(rng));
    const bool outlier = i % 4 == 0;
    q.push_back(outlier ? Eigen::Vector3d(u(rng), u(rng), u(rng)) : T * p.back());
    w.push_back(outlier ? 0.0 : 1.0);
  }
  const HornResult h = HornAlign(p, q, w);
  ASSERT_TRUE(h.valid);
  EXPECT_LT(RotationAngleBetween(h.T_target_source, T), 1e-9);
  EXPECT_GT(RotationAngleBetween(HornAlign(p, q).T_target_source, T), 1e-3) << "the outliers matter unweighted";
}

TEST(Horn, CollinearPointsLeaveTheRotationOpen) {
  std::vector<Eigen::Vector3d> p, q;
  for (int i = 0; i < 10; ++i) {
    p.emplace_back(i * 0.1, 0, 0);
    q.emplace_back(i * 0.1, 1, 0);
  }
  const HornResult h = HornAlign(p, q);
  ASSERT_TRUE(h.valid);
  EXPECT_LT(h.eigen_gap, 1e-9);
}

TEST(Horn, TooFewOrBadPairs) {
  EXPECT_FALSE(HornAlign({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}).valid);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(HornAlign({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, {1, 0, 0}, {nan, 1, 0}}).valid);
  EXPECT_THROW(HornAlign({{0, 0, 0}}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace facet::registration
