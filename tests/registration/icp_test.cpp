// ICP on simulated SR-3000 frames of the room from two poses (known relative pose), from perturbed
// starts, both metrics, forward and inverse; the failure signals on degenerate and disjoint input.
#include "facet/registration/icp.hpp"

#include <gtest/gtest.h>

#include <random>

#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "room_pair.hpp"
#include "sheet_cloud.hpp"

namespace facet::registration {
namespace {

void ExpectNear(const IcpResult& r, const Pose3& truth, double max_m, double max_deg) {
  EXPECT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
  EXPECT_LT(TranslationDistanceBetween(r.T_target_source, truth), max_m);
  EXPECT_LT(RotationAngleBetween(r.T_target_source, truth) * 180.0 / M_PI, max_deg);
}

TEST(Icp, RoomPairFromPerturbedStartsBothMetrics) {
  const PairFixture f = RoomPair();
  ASSERT_GT(TranslationDistanceBetween(f.truth, Pose3()), 0.1) << "the frames must differ";
  for (const IcpMetric metric : {IcpMetric::kPointToPlane, IcpMetric::kPointToPoint}) {
    IcpConfig config;
    config.metric = metric;
    config.max_iterations = metric == IcpMetric::kPointToPoint ? 200 : 50;
    int k = 0;
    for (const auto& [angle_deg, shift] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0.2}, {20, 0.3}, {30, 0.5}}) {
      SCOPED_TRACE((metric == IcpMetric::kPointToPlane ? "point-to-plane " : "point-to-point ") +
                   std::to_string(angle_deg) + " deg " + std::to_string(shift) + " m");
      const Pose3 start = Perturbation(angle_deg * M_PI / 180.0, shift, 100 + k++) * f.truth;
      config.max_correspondence_m = std::max(0.5, 2.0 * shift + 0.05 * angle_deg);
      ExpectNear(AlignIcp(f.source, f.target, start, config), f.truth, 0.02, 0.5);
    }
  }
}

TEST(Icp, InverseOfThePairIsTheInversePose) {
  const PairFixture f = RoomPair();
  const IcpResult forward = AlignIcp(f.source, f.target);
  const IcpResult inverse = AlignIcp(f.target, f.source);
  ExpectNear(forward, f.truth, 0.02, 0.5);
  ExpectNear(inverse, f.truth.Inverse(), 0.02, 0.5);
  const Pose3 round_trip = forward.T_target_source * inverse.T_target_source;
  EXPECT_LT(TranslationDistanceBetween(round_trip, Pose3()), 0.02);
}

TEST(Icp, SinglePlaneIsDegenerateNotConverged) {
  const PointCloud plane = SheetCloud(40, 0.05, true);
  for (const IcpMetric metric : {IcpMetric::kPointToPlane, IcpMetric::kPointToPoint}) {
    IcpConfig config;
    config.metric = metric;
    const IcpResult r = AlignIcp(plane, plane, Pose3(Eigen::Quaterniond::Identity(), {0.02, 0.01, 0.0}), config);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.status, IcpStatus::kDegenerate) << r.reason;
    EXPECT_FALSE(r.reason.empty());
  }
}

TEST(Icp, LinesEmptyAndDisjointInputAreReported) {
  PointCloud line;
  for (int i = 0; i < 100; ++i) line.points.emplace_back(static_cast<float>(i) * 0.01f, 0.0f, 1.0f);
  line.width = 100;
  const IcpResult l = AlignIcp(line, line);
  EXPECT_FALSE(l.converged);
  EXPECT_TRUE(l.status == IcpStatus::kDegenerate || l.status == IcpStatus::kNoOverlap) << ToString(l.status);

  EXPECT_EQ(AlignIcp(PointCloud{}, line).status, IcpStatus::kTooFewPoints);

  const PointCloud surface = SheetCloud(30, 0.05, false);
  PointCloud far = surface;
  for (auto& p : far.points) p.x() += 50.0f;
  const IcpResult d = AlignIcp(far, surface);
  EXPECT_FALSE(d.converged);
  EXPECT_EQ(d.status, IcpStatus::kNoOverlap) << d.reason;

  PointCloud with_nan = surface;
  with_nan.points[7] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const IcpResult n = AlignIcp(with_nan, surface, Pose3(Eigen::Quaterniond::Identity(), {0.01, 0.0, 0.0}));
  EXPECT_TRUE(n.converged) << n.reason;
  EXPECT_LT(n.T_target_source.translation.norm(), 1e-3);
}

// The target's count of valid points stops at the sixth (session 17); the boundary and the reason's
// count hold: 5 valid among NaN pixels is too few, 6 is not.
TEST(Icp, TargetNeedsSixValidPointsAmongItsNans) {
  const PointCloud surface = SheetCloud(30, 0.05, false);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const std::size_t valid : {std::size_t{5}, std::size_t{6}}) {
    PointCloud target = surface;
    for (std::size_t i = 0; i < target.points.size(); ++i)
      if (i % 100 != 0 || i / 100 >= valid) target.points[i] = Eigen::Vector3f::Constant(nan);
    ASSERT_EQ(target.CountValid(), valid);
    const IcpResult r = AlignIcp(surface, target);
    if (valid < 6) {
      EXPECT_EQ(r.status, IcpStatus::kTooFewPoints);
      EXPECT_NE(r.reason.find("target 5 valid points"), std::string::npos) << r.reason;
    } else {
      EXPECT_NE(r.status, IcpStatus::kTooFewPoints) << r.reason;
    }
  }
}

TEST(Icp, RejectsBadConfig) {
  IcpConfig c;
  c.max_correspondence_m = -1;
  EXPECT_THROW(AlignIcp(SheetCloud(5, 0.1, false), SheetCloud(5, 0.1, false), {}, c), std::invalid_argument);
  c = {};
  c.min_overlap = 0;
  EXPECT_THROW(Validate(c), std::invalid_argument);
  c = {};
  c.min_correspondence_m = 2.0;
  EXPECT_THROW(Validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace facet::registration
