#include "facet/core/intrinsics.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace facet {
namespace {

CameraIntrinsics Distorted() {
  CameraIntrinsics k = CameraIntrinsics::FromFieldOfView(640, 480, 1.0, 0.8);
  k.k1 = -0.21;
  k.k2 = 0.05;
  k.k3 = -0.004;
  k.p1 = 0.001;
  k.p2 = -0.0007;
  return k;
}

TEST(Intrinsics, ProjectBackProjectDepthRoundTrip) {
  const CameraIntrinsics k = Distorted();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 639.0), v(0.0, 479.0), z(0.3, 8.0);
  for (int i = 0; i < 2000; ++i) {
    const double pu = u(rng), pv = v(rng), depth = z(rng);
    const Eigen::Vector3d p = k.BackProjectDepth(pu, pv, depth);
    EXPECT_NEAR(p.z(), depth, 1e-12);
    const auto px = k.Project(p);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), pu, 1e-6);
    EXPECT_NEAR(px->y(), pv, 1e-6);
  }
}

TEST(Intrinsics, RangeBackProjectionHasThatRange) {
  const CameraIntrinsics k = Distorted();
  const Eigen::Vector3d p = k.BackProjectRange(12.0, 400.0, 3.25);
  EXPECT_NEAR(p.norm(), 3.25, 1e-12);
  const auto px = k.Project(p);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 12.0, 1e-6);
  EXPECT_NEAR(px->y(), 400.0, 1e-6);
}

TEST(Intrinsics, PrincipalPointLooksAlongAxis) {
  const CameraIntrinsics k = CameraIntrinsics::FromFieldOfView(176, 144, 47.5 * std::numbers::pi / 180,
                                                               39.6 * std::numbers::pi / 180);
  const Eigen::Vector3d ray = k.RayThroughPixel(k.cx, k.cy);
  EXPECT_NEAR(ray.x(), 0.0, 1e-12);
  EXPECT_NEAR(ray.y(), 0.0, 1e-12);
  // The image edges see half the field of view.
  const Eigen::Vector3d edge = k.RayThroughPixel(-0.5, k.cy);
  EXPECT_NEAR(std::atan2(-edge.x(), edge.z()), 0.5 * 47.5 * std::numbers::pi / 180, 1e-9);
}

TEST(Intrinsics, BehindCameraDoesNotProject) {
  EXPECT_FALSE(Distorted().Project({0.1, 0.2, -1.0}).has_value());
  EXPECT_FALSE(Distorted().Project({0.1, 0.2, 0.0}).has_value());
}

TEST(Intrinsics, ValidateNamesField) {
  CameraIntrinsics k = Distorted();
  k.fy = -1;
  try {
    Validate(k);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fy"), std::string::npos);
  }
}

}  // namespace
}  // namespace facet
