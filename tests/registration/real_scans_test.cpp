// Real scans without ground truth (issue 5's evaluations; numbers in docs/registration.md):
// pcl-registration-pairs, the pairwise tutorial's Kinect captures 1→2, 2→3 and 1→3; the chained
// 1→2·2→3 must agree with the direct 1→3 (cycle consistency). (3dtk-kurt3d-scans is measured in
// the docs only: ICP lands 4–10 cm / 0.9–1.9° from slam6d's frames whatever the metric or voxel,
// unexplained so far, so there is no assertion to make yet.)
#include <gtest/gtest.h>

#include <cstdio>

#include "facet/io/pcd.hpp"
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

}  // namespace
}  // namespace facet::registration
