#include "facet/core/pose.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace facet {
namespace {

TEST(Pose2, ComposeInverseIsIdentity) {
  const Pose2 a(1.5, -2.0, 2.8);
  const Pose2 i = a * a.Inverse();
  EXPECT_NEAR(i.x, 0.0, 1e-12);
  EXPECT_NEAR(i.y, 0.0, 1e-12);
  EXPECT_NEAR(i.theta, 0.0, 1e-12);
}

TEST(Pose2, MatchesMatrixComposition) {
  const Pose2 a(1.0, 2.0, 0.7), b(-0.3, 0.5, 2.9);
  const Eigen::Matrix3d m = a.Matrix() * b.Matrix();
  const Pose2 c = a * b;
  EXPECT_TRUE(m.isApprox(c.Matrix(), 1e-12));
  EXPECT_GT(c.theta, -std::numbers::pi);
  EXPECT_LE(c.theta, std::numbers::pi);
}

TEST(Pose3, InverseAndMatrixAgree) {
  const Pose3 a(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())),
                Eigen::Vector3d(0.3, -1.0, 2.0));
  EXPECT_TRUE((a * a.Inverse()).Matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12));
  const Eigen::Vector3d p(1, 2, 3);
  EXPECT_TRUE((a * p).isApprox((a.Matrix() * p.homogeneous()).head<3>(), 1e-12));
  EXPECT_TRUE(Pose3::FromMatrix(a.Matrix()).Matrix().isApprox(a.Matrix(), 1e-12));
  EXPECT_NEAR(RotationAngleBetween(a, Pose3()), 0.4, 1e-12);
}

TEST(Pose3, FromPose2RotatesAboutZ) {
  const Pose2 p(1, 2, std::numbers::pi / 2);
  const Eigen::Vector3d q = Pose3::FromPose2(p) * Eigen::Vector3d(1, 0, 5);
  EXPECT_TRUE(q.isApprox(Eigen::Vector3d(1, 3, 5), 1e-12));
}

}  // namespace
}  // namespace facet
