// The local-offset test after growing (LocalOffsetConfig): its quantile, its bad input, and the
// simulated Kinect room's table, whose 3 cm faces lie within γ of the top's plane and were taken
// by the top whole (docs/planes.md, "Table faces, session 17").
#include "../../src/segmentation/detail/local_offsets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "facet/segmentation/ransac_icp.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "synthetic_scene.hpp"

namespace facet {
namespace {

TEST(LocalOffsets, BonferroniQuantileIsTheTwoSidedNormalQuantile) {
  EXPECT_NEAR(detail::BonferroniQuantile(0.05, 1), 1.959963984540054, 1e-9);
  EXPECT_NEAR(detail::BonferroniQuantile(0.01, 1), 2.5758293035489, 1e-9);
  for (const std::size_t n : {10u, 25344u, 307200u}) {  // the oracle: P(|Z| > z) = α / n
    const double z = detail::BonferroniQuantile(0.05, n);
    EXPECT_NEAR(std::erfc(z / std::sqrt(2.0)) * static_cast<double>(n), 0.05, 1e-9) << n;
  }
  EXPECT_GT(detail::BonferroniQuantile(0.05, 307200), detail::BonferroniQuantile(0.05, 25344));
}

void ExpectThrowNaming(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(LocalOffsets, BadConfigNamesTheField) {
  PointCloud cloud;  // validation comes before any look at the cloud
  for (const std::uint32_t w : {0u, 1u, 4u, 17u}) {
    GrowConfig grow;
    grow.local_offsets.window_px = w;
    ExpectThrowNaming([&] { GrowRegionsOrganized(cloud, grow); }, "LocalOffsetConfig.window_px");
    RansacIcpConfig ransac;
    ransac.local_offsets.window_px = w;
    ExpectThrowNaming([&] { ExtractPlanesRansacIcp(cloud, ransac); }, "LocalOffsetConfig.window_px");
  }
  for (const double a : {0.0, 1.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    GrowConfig grow;
    grow.local_offsets.alpha = a;
    ExpectThrowNaming([&] { GrowRegionsOrganized(cloud, grow); }, "LocalOffsetConfig.alpha");
  }
}

std::vector<std::uint32_t> PlaneTruth(const PointCloud& cloud) {
  const ExtraField* f = cloud.FindExtra("plane_id");
  std::vector<std::uint32_t> t(cloud.size(), 0);
  for (std::size_t i = 0; f != nullptr && i < cloud.size(); ++i)
    t[i] = static_cast<std::uint32_t>(f->values[i]);
  return t;
}

/// Best overlap of truth plane `id` (as testing::BestOverlaps, for one label).
double OverlapOf(const std::vector<std::uint32_t>& truth, const SegmentationResult& r, std::uint32_t id) {
  std::vector<std::uint32_t> only(truth.size(), 0);
  for (std::size_t i = 0; i < truth.size(); ++i) only[i] = truth[i] == id ? 1u : 0u;
  const auto o = testing::BestOverlaps(only, r, 1);
  return o.empty() ? 0.0 : o[0];
}

// The simulated Kinect room of SimulatedScenes (seed 7, frame 1 of three): the table top (truth
// 18, 9.5 k points) is seen at |n·u| ≈ 0.2 and held its front face (13) and side face (15) whole,
// so the top was a poor detection and the faces were missed. The test releases the faces (3 cm
// under the top's plane: local means ~1.5 cm against the top's ~1.5 mm noise) and they are grown
// on their own. On this draw: top 0.842 -> 0.969, front face 0.123 -> 0.466, side face 0.035 -> 0.206
// (without the test both assertions fail).
TEST(LocalOffsets, KinectRoomTableFacesLeaveTheTop) {
  const sensor::RoomConfig config;
  const sensor::RayCaster caster(sensor::MakeRoom(config));
  const PointCloud cloud = sensor::SimulateRangeCamera(caster, sensor::KinectCamera(),
                                                       sensor::CameraPose(sensor::RoomPath(config, 3)[1]), 7);
  const auto truth = PlaneTruth(cloud);
  GrowConfig grow;
  grow.thresholds.noise_aware = true;
  grow.thresholds.noise = RangeNoiseModel::Kinect();
  grow.local_offsets.enabled = true;
  const auto with = GrowRegionsOrganized(cloud, grow);
  ASSERT_EQ(with.status, SegmentationStatus::kOk);
  grow.local_offsets.enabled = false;
  const auto without = GrowRegionsOrganized(cloud, grow);
  ASSERT_EQ(without.status, SegmentationStatus::kOk);
  const double top = OverlapOf(truth, with, 18), top_before = OverlapOf(truth, without, 18);
  const double front = OverlapOf(truth, with, 13), front_before = OverlapOf(truth, without, 13);
  const double side = OverlapOf(truth, with, 15), side_before = OverlapOf(truth, without, 15);
  EXPECT_GE(top, 0.95) << "without the test " << top_before;
  EXPECT_GE(front, 0.4) << "without the test " << front_before;
  // Not yet a correct detection (docs/planes.md): the front face loses pixels to the near legs'
  // region (2.5 cm behind its plane, σ ≈ 1 cm), the 3 px wide side face to the top and a strip of
  // the back wall. Printed for the record.
  std::printf("table top %.3f (%.3f without the test), front face %.3f (%.3f), side face %.3f (%.3f)\n", top,
              top_before, front, front_before, side, side_before);
  // Every other truth plane of more than 2 000 points stays a correct detection.
  for (double o : testing::BestOverlaps(truth, with, 2000)) EXPECT_GE(o, 0.8);
  // Deterministic.
  grow.local_offsets.enabled = true;
  EXPECT_EQ(GrowRegionsOrganized(cloud, grow).labels, with.labels);
}

// The same frame with RANSAC + ICP (connected collection, the noise-aware default).
TEST(LocalOffsets, KinectRoomTableFacesLeaveTheTopRansacIcp) {
  const sensor::RoomConfig config;
  const sensor::RayCaster caster(sensor::MakeRoom(config));
  const PointCloud cloud = sensor::SimulateRangeCamera(caster, sensor::KinectCamera(),
                                                       sensor::CameraPose(sensor::RoomPath(config, 3)[1]), 7);
  const auto truth = PlaneTruth(cloud);
  RansacIcpConfig ransac;
  ransac.noise_aware = true;
  ransac.noise = RangeNoiseModel::Kinect();
  ransac.local_offsets.enabled = true;
  const auto with = ExtractPlanesRansacIcp(cloud, ransac);
  ASSERT_EQ(with.status, SegmentationStatus::kOk);
  ransac.local_offsets.enabled = false;
  const auto without = ExtractPlanesRansacIcp(cloud, ransac);
  ASSERT_EQ(without.status, SegmentationStatus::kOk);
  const double top = OverlapOf(truth, with, 18), top_before = OverlapOf(truth, without, 18);
  EXPECT_GE(top, 0.95) << "without the test " << top_before;
  for (double o : testing::BestOverlaps(truth, with, 2000)) EXPECT_GE(o, 0.8);
}

// The paper's fixed thresholds are seed 000 as written: the test does not run even when enabled.
TEST(LocalOffsets, FixedModeIsUnchanged) {
  const sensor::RoomConfig config;
  const sensor::RayCaster caster(sensor::MakeRoom(config));
  const PointCloud cloud = sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(),
                                                       sensor::CameraPose(sensor::RoomPath(config, 3)[1]), 7);
  GrowConfig grow;
  grow.local_offsets.enabled = true;
  const auto a = GrowRegionsOrganized(cloud, grow);
  grow.local_offsets.enabled = false;
  EXPECT_EQ(GrowRegionsOrganized(cloud, grow).labels, a.labels);
}

}  // namespace
}  // namespace facet
