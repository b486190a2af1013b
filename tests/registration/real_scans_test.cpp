// Real scans without ground truth (issue 5's evaluations; numbers in docs/registration.md):
// pcl-registration-pairs, the pairwise tutorial's Kinect captures 1→2, 2→3 and 1→3; the chained
// 1→2·2→3 must agree with the direct 1→3 (cycle consistency). 3dtk-kurt3d-scans: the .frames
// reading (column-major, left-handed axes converted) against the row-major misreading, and ICP
// from the .pose against slam6d's frames by how much of scan001/002 lies on scan000 (the frames
// are one slam6d run, not truth: docs/registration.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "facet/io/pcd.hpp"
#include "facet/io/threedtk.hpp"
#include "facet/registration/icp.hpp"
#include "support/test_data.hpp"

namespace facet::registration {
namespace {

double DegreesOf(double rad) { return rad * 180.0 / M_PI; }

TEST(RealScans, PclCapturesAreCycleConsistent) {
  FACET_REQUIRE_SHARED(dir, "pcl-registration-pairs/tutorials/pairwise");
  std::vector<PointCloud> c;
  for (const char* f : {"capture0001.pcd", "capture0002.pcd", "capture0003.pcd"}) c.push_back(io::ReadPcd(dir / f));
  const IcpResult r12 = AlignIcp(c[1], c[0]), r23 = AlignIcp(c[2], c[1]), r13 = AlignIcp(c[2], c[0]);
  for (const IcpResult* r : {&r12, &r23, &r13})
    std::printf("[ pcl ] %s: %s, t = %.3f m, %.2f deg, rmse %.4f m, overlap %.2f\n",
                r == &r12 ? "2->1" : r == &r23 ? "3->2" : "3->1", ToString(r->status).c_str(),
                r->T_target_source.translation.norm(), DegreesOf(RotationAngleBetween(r->T_target_source, Pose3())),
                r->rmse_m, r->overlap);
  ASSERT_TRUE(r12.converged && r23.converged && r13.converged) << r12.reason << r23.reason << r13.reason;
  const Pose3 chained = r12.T_target_source * r23.T_target_source;
  const double dm = TranslationDistanceBetween(chained, r13.T_target_source);
  const double ddeg = DegreesOf(RotationAngleBetween(chained, r13.T_target_source));
  std::printf("[ pcl ] cycle 1->2->3 vs 1->3: %.1f mm, %.3f deg\n", 1e3 * dm, ddeg);
  EXPECT_LT(dm, 0.02);
  EXPECT_LT(ddeg, 0.5);
}

// The share of `source` within 20 cm of `target` at `pose` (one ICP iteration's pairs, before its step).
double OverlapAt(const PointCloud& source, const PointCloud& target, const Pose3& pose) {
  IcpConfig c;
  c.max_iterations = 1;
  c.max_correspondence_m = 0.2;
  c.min_overlap = 1e-3;
  c.target_search = IcpTargetSearch::kKdTree;  // the nearest scan000 point, whatever the default search
  return AlignIcp(source, target, pose, c).overlap;
}

// ICP with `config` from each scan's .pose against slam6d's frames (and the frames' reading).
void CheckThreeDtkScans(const std::filesystem::path& dir, const IcpConfig& config) {
  const PointCloud target = io::Read3dtkScan(dir / "scan000.3d");
  for (const char* name : {"scan001", "scan002"}) {
    SCOPED_TRACE(name);
    const std::string stem = (dir / name).string();
    const PointCloud source = io::Read3dtkScan(stem + ".3d");
    const Pose3 frames = io::Read3dtkFrames(stem + ".frames").back();  // scan000's frames are the identity
    const Pose3 odometry = io::Read3dtkPose(stem + ".pose");
    Pose3 row_major = frames;  // the rotation read as if the file were row-major
    row_major.rotation = frames.rotation.conjugate();
    const IcpResult icp = AlignIcp(source, target, odometry, config);
    const double at_frames = OverlapAt(source, target, frames), at_row_major = OverlapAt(source, target, row_major);
    const double at_icp = OverlapAt(source, target, icp.T_target_source);
    std::printf("[ 3dtk ] %s: within 20 cm at the frames %.3f, row-major %.3f, odometry %.3f, ICP %.3f (%s, "
                "%.1f cm / %.2f deg from the frames)\n",
                name, at_frames, at_row_major, OverlapAt(source, target, odometry), at_icp,
                ToString(icp.status).c_str(), 100 * TranslationDistanceBetween(icp.T_target_source, frames),
                DegreesOf(RotationAngleBetween(icp.T_target_source, frames)));
    EXPECT_GT(at_frames, at_row_major + 0.03) << "the column-major reading must align the scans better";
    EXPECT_TRUE(icp.converged) << icp.reason;
    EXPECT_GE(at_icp, at_frames) << "ICP's pose puts less of the scan on scan000 than slam6d's";
  }
}

TEST(RealScans, ThreeDtkFramesReadColumnMajorAndIcpAlignsAtLeastAsWell) {
  FACET_REQUIRE_SHARED(dir, "3dtk-kurt3d-scans/dat");
  CheckThreeDtkScans(dir, IcpConfig{});
}

// The voxel-plane search on the same scans: the pose used to cycle among a few poses as points
// changed cells (max_iterations on both scans); a return to one of the last four poses now ends the phase.
TEST(RealScans, VoxelPlanesSettleOnThe3dtkScans) {
  FACET_REQUIRE_SHARED(dir, "3dtk-kurt3d-scans/dat");
  IcpConfig config;
  config.target_search = IcpTargetSearch::kVoxelPlanes;
  CheckThreeDtkScans(dir, config);
}

}  // namespace
}  // namespace facet::registration
