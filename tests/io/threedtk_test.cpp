#include "facet/io/threedtk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "support/format_error.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using facet::testing::ExpectFormatError;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ThreeDtkScan, RealScanCountAndConvertedRanges) {
  FACET_REQUIRE_SHARED(path0, "3dtk-kurt3d-scans/dat/scan000.3d");
  const PointCloud c0 = Read3dtkScan(path0);
  ASSERT_EQ(c0.size(), 81360u);
  EXPECT_FALSE(c0.HasIntensity());
  // First line "10.1 0 0": 10.1 cm to the right → 0.101 m to the right = −y.
  EXPECT_NEAR(c0.points[0].y(), -0.101, 1e-6);
  EXPECT_EQ(c0.points[0].x(), 0.0f);
  // PROVENANCE (scan001): x ≈ [-3277, 3199], y ≈ [-754, 2457], z ≈ [0, 3276] cm
  // → Facet x = z/100, y = −x/100, z = y/100 [m].
  FACET_REQUIRE_SHARED(path1, "3dtk-kurt3d-scans/dat/scan001.3d");
  const PointCloud c = Read3dtkScan(path1);
  ASSERT_EQ(c.size(), 81360u);
  const BoundingBox b = c.Bounds();
  EXPECT_NEAR(b.min.x(), 0.0, 0.01);
  EXPECT_NEAR(b.max.x(), 32.76, 0.01);
  EXPECT_NEAR(b.min.y(), -31.99, 0.01);
  EXPECT_NEAR(b.max.y(), 32.77, 0.01);
  EXPECT_NEAR(b.min.z(), -7.54, 0.01);
  EXPECT_NEAR(b.max.z(), 24.57, 0.01);
}

TEST(ThreeDtkScan, SizeHeaderReflectanceAndRoundTrip) {
  const PointCloud c = Parse3dtkScan("360 x 225\n100 200 300 0.5\n-50 0 1000 1\n", "mem.3d");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(3.0f, -1.0f, 2.0f));
  EXPECT_EQ(c.intensity, (std::vector<float>{0.5f, 1.0f}));
  const auto dir = facet::testing::ScratchDir();
  PointCloud with_invalid = c;
  with_invalid.points.emplace_back(NAN, 0, 0);
  with_invalid.intensity.push_back(3);
  with_invalid.width = 3;
  Write3dtkScan(dir / "s.3d", with_invalid);
  const PointCloud back = Read3dtkScan(dir / "s.3d");
  EXPECT_EQ(back.points, c.points);
  EXPECT_EQ(back.intensity, c.intensity);
}

TEST(ThreeDtkScan, BadLines) {
  ExpectFormatError([] { Parse3dtkScan("1 2\n", "bad.3d"); }, "bad.3d", ":1:");
  ExpectFormatError([] { Parse3dtkScan("1 2 3\n1 2 3 4\n", "bad.3d"); }, "bad.3d", ":2:");
  ExpectFormatError([] { Parse3dtkScan("1 2 3\n1 two 3\n", "bad.3d"); }, "bad.3d", "two");
}

TEST(ThreeDtkPose, PoseAgreesWithSlam6dFramesOnRealData) {
  for (const char* scan : {"scan001", "scan002"}) {
    FACET_REQUIRE_SHARED(pose_path, std::string("3dtk-kurt3d-scans/dat/") + scan + ".pose");
    FACET_REQUIRE_SHARED(frames_path, std::string("3dtk-kurt3d-scans/dat/") + scan + ".frames");
    const Pose3 pose = Read3dtkPose(pose_path);
    const std::vector<Pose3> frames = Read3dtkFrames(frames_path);
    ASSERT_GE(frames.size(), 3u);
    // The frames are slam6d's ICP refinement of the .pose: a few cm and < 3° apart.
    EXPECT_LT(TranslationDistanceBetween(pose, frames.back()), 0.05) << scan;
    EXPECT_LT(RotationAngleBetween(pose, frames.back()), 3.0 * kDeg) << scan;
    EXPECT_LT(RotationAngleBetween(pose, frames.back()), 1.0 * kDeg)
        << scan;  // Rx·Ry·Rz; the other sign gives ~2.7°
  }
  FACET_REQUIRE_SHARED(frames1, "3dtk-kurt3d-scans/dat/scan001.frames");
  // Last line translation (-3.6331, -9.08315, 156.796) cm → (1.56796, 0.036331, -0.0908315) m.
  const Pose3 last = Read3dtkFrames(frames1).back();
  EXPECT_NEAR(last.translation.x(), 1.56796, 1e-9);
  EXPECT_NEAR(last.translation.y(), 0.036331, 1e-9);
  EXPECT_NEAR(last.translation.z(), -0.0908315, 1e-9);
  FACET_REQUIRE_SHARED(pose0, "3dtk-kurt3d-scans/dat/scan000.pose");
  const Pose3 origin = Read3dtkPose(pose0);
  EXPECT_LT(origin.translation.norm(), 1e-12);
  EXPECT_LT(RotationAngleBetween(origin, Pose3()), 1e-12);
}

TEST(ThreeDtkPose, PointsAndPosesConvertConsistently) {
  // A pose that maps a 3DTK point p to q (in cm, left-handed) must map the converted p to the converted q.
  const Pose3 pose = Parse3dtkPose("10 -20 30\n5 -10 15\n", "mem.pose");
  const double rx = 5 * kDeg, ry = -10 * kDeg, rz = 15 * kDeg;
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  const Eigen::Vector3d p3(100, 50, 400);
  const Eigen::Vector3d q3 = r * p3 + Eigen::Vector3d(10, -20, 30);
  const PointCloud pc = Parse3dtkScan("100 50 400\n", "p.3d");
  const PointCloud qc = Parse3dtkScan(
      std::to_string(q3.x()) + " " + std::to_string(q3.y()) + " " + std::to_string(q3.z()) + "\n", "q.3d");
  EXPECT_LT((pose * pc.points[0].cast<double>() - qc.points[0].cast<double>()).norm(), 1e-5);
}

TEST(ThreeDtkPose, WriteReadRoundTrips) {
  const auto dir = facet::testing::ScratchDir();
  const Pose3 pose(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized())),
                   Eigen::Vector3d(1.5, -2.25, 0.125));
  Write3dtkPose(dir / "a.pose", pose);
  const Pose3 back = Read3dtkPose(dir / "a.pose");
  EXPECT_LT(TranslationDistanceBetween(pose, back), 1e-12);
  EXPECT_LT(RotationAngleBetween(pose, back), 1e-9);
  const std::vector<Pose3> frames{Pose3(), pose, pose * pose};
  Write3dtkFrames(dir / "a.frames", frames);
  const std::vector<Pose3> frames_back = Read3dtkFrames(dir / "a.frames");
  ASSERT_EQ(frames_back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(TranslationDistanceBetween(frames[i], frames_back[i]), 1e-12);
    EXPECT_LT(RotationAngleBetween(frames[i], frames_back[i]), 1e-9);
  }
}

TEST(ThreeDtkPose, BadPoseAndFramesFiles) {
  ExpectFormatError([] { Parse3dtkPose("1 2 3\n4 5\n", "bad.pose"); }, "bad.pose", "found 5");
  ExpectFormatError([] { Parse3dtkPose("1 2 3\n4 5 6\n7\n", "bad.pose"); }, "bad.pose", ":3:");
  ExpectFormatError([] { Parse3dtkPose("1 nan 3\n4 5 6\n", "bad.pose"); }, "bad.pose", "not finite");
  ExpectFormatError([] { Parse3dtkPose("1 2 3\n4 5 x\n", "bad.pose"); }, "bad.pose", ":2:");
  ExpectFormatError([] { Parse3dtkFrames("1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\n", "bad.frames"); }, "bad.frames",
                    ":1:");
  ExpectFormatError(
      [] {
        Parse3dtkFrames("1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1 2\n",
                        "bad.frames");
      },
      "bad.frames", ":2: matrix is not rigid");
  ExpectFormatError([] { Parse3dtkFrames("2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n", "bad.frames"); },
                    "bad.frames", "not a rotation");
  ExpectFormatError([] { Parse3dtkFrames("-1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n", "bad.frames"); },
                    "bad.frames", "not a rotation");
  EXPECT_TRUE(Parse3dtkFrames("", "empty.frames").empty());
}

}  // namespace
}  // namespace facet::io
