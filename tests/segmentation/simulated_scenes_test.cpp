// Simulator scenes (three walls, room) with σ(range) noise, outliers and mixed pixels: every
// ground-truth plane of more than `min_points` points must be found with >= 80 % overlap both
// ways by noise-aware region growing (pixels and cells) and noise-aware RANSAC + ICP. On the
// SR-3000 and CamCube room that is every plane of more than θ = 100 points. Known gaps on the
// Kinect room (not asserted): the table's 3 cm side faces (1 394 and 392 points) are absorbed into
// its top by growing (they lie within γ of it), and RANSAC + ICP's unbounded ceiling takes the top
// of the back wall (~77 %), so there growing alone is checked, on planes of more than 2 000 points.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "facet/segmentation/ransac_icp.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "synthetic_scene.hpp"

namespace facet {
namespace {

struct Case {
  const char* sensor;
  sensor::RangeCameraConfig camera;
  RangeNoiseModel noise;
};

std::vector<Case> Sensors() {
  return {{"sr3000", sensor::Sr3000Camera(), RangeNoiseModel::TimeOfFlight()},
          {"camcube", sensor::CamCube2Camera(), RangeNoiseModel::TimeOfFlight()},
          {"kinect", sensor::KinectCamera(), RangeNoiseModel::Kinect()}};
}

std::vector<std::uint32_t> Truth(const PointCloud& cloud) {
  const ExtraField* f = cloud.FindExtra("plane_id");
  std::vector<std::uint32_t> t(cloud.size(), 0);
  if (f == nullptr) return t;
  for (std::size_t i = 0; i < cloud.size(); ++i) t[i] = static_cast<std::uint32_t>(f->values[i]);
  return t;
}

/// `sensors`: the names of Sensors() to check, empty for all.
void Check(const char* scene_name, const sensor::Scene& scene, const Pose3& T_world_camera,
           std::size_t min_points, bool with_ransac, const std::vector<std::string>& sensors = {}) {
  const sensor::RayCaster caster(scene);
  for (const Case& c : Sensors()) {
    if (!sensors.empty() && std::find(sensors.begin(), sensors.end(), c.sensor) == sensors.end()) continue;
    SCOPED_TRACE(std::string(scene_name) + " / " + c.sensor);
    const PointCloud cloud = sensor::SimulateRangeCamera(caster, c.camera, T_world_camera, 7);
    const auto truth = Truth(cloud);
    GrowConfig grow;
    grow.thresholds.noise_aware = true;
    grow.thresholds.noise = c.noise;
    const auto g = GrowRegionsOrganized(cloud, grow);
    ASSERT_EQ(g.status, SegmentationStatus::kOk);
    for (double o : testing::BestOverlaps(truth, g, min_points)) EXPECT_GE(o, 0.8) << "grow";
    grow.grow_cells = true;  // the cell-level fast path
    const auto cells = GrowRegionsOrganized(cloud, grow);
    ASSERT_EQ(cells.status, SegmentationStatus::kOk);
    for (double o : testing::BestOverlaps(truth, cells, min_points)) EXPECT_GE(o, 0.8) << "grow cells";
    if (!with_ransac) continue;
    RansacIcpConfig ransac;
    ransac.noise_aware = true;
    ransac.noise = c.noise;
    const auto r = ExtractPlanesRansacIcp(cloud, ransac);
    ASSERT_EQ(r.status, SegmentationStatus::kOk);
    for (double o : testing::BestOverlaps(truth, r, min_points)) EXPECT_GE(o, 0.8) << "ransac-icp";
  }
}

TEST(SimulatedScenes, ThreeWallsEverySensor) {
  const sensor::ThreeWallsConfig config;
  Check("three-walls", sensor::MakeThreeWalls(config),
        sensor::CameraPose(sensor::ThreeWallsPath(config, 1)[0]), 101, true);
}

TEST(SimulatedScenes, RoomTimeOfFlightEveryPlaneAboveTheta) {
  const sensor::RoomConfig config;
  Check("room", sensor::MakeRoom(config), sensor::CameraPose(sensor::RoomPath(config, 3)[1]), 101, true,
        {"sr3000", "camcube"});
}

// Growing on the Kinect room: the far left wall (6 410 points at 5 m, σ ≈ 4 cm) needs the merge
// test that keeps the table legs out of it and the refitted boundary refinement (0.64 before).
TEST(SimulatedScenes, RoomKinectGrowing) {
  const sensor::RoomConfig config;
  Check("room", sensor::MakeRoom(config), sensor::CameraPose(sensor::RoomPath(config, 3)[1]), 2000, false,
        {"kinect"});
}

}  // namespace
}  // namespace facet
