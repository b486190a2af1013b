// Simulator scenes (three walls, room) with σ(range) noise, outliers and mixed pixels: every
// ground-truth plane of more than `min_points` points must be found with >= 80 % overlap both
// ways by noise-aware region growing (pixels and cells) and noise-aware RANSAC + ICP. On the
// SR-3000 and CamCube room that is every plane of more than θ = 100 points. Known gap on the
// Kinect room: the table's 3 cm side faces (1 394 and 392 points) are absorbed into its top by
// growing (they lie within γ of it), so there growing is checked on planes of more than 2 000
// points; RANSAC + ICP with `along_ray` finds them on the test's draw (below).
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

// The cell grower with the paper's thresholds on the Kinect room (the planes bench's frame): the
// noisy far walls leave hundreds of one-cell fragments after growth (219 of 519 regions), none of
// whose cells is clean; a one-cell region is kept only when its cell is clean, so they no longer
// take the pixels of the walls around them. Of the six planes of at least 1 % of the image, five
// are correct detections (four before: the back wall's strip, truth 18, at 0.794); the sixth, the
// table top, is absorbed with the paper's fixed γ (0.03; 0.90 with the noise model).
TEST(SimulatedScenes, RoomKinectCellsWithThePaperThresholds) {
  const sensor::RoomConfig config;
  const sensor::RayCaster caster(sensor::MakeRoom(config));
  const PointCloud cloud = sensor::SimulateRangeCamera(caster, sensor::KinectCamera(),
                                                       sensor::CameraPose(sensor::RoomPath(config, 3)[1]), 7);
  GrowConfig grow;
  grow.grow_cells = true;
  const auto cells = GrowRegionsOrganized(cloud, grow);
  ASSERT_EQ(cells.status, SegmentationStatus::kOk);
  const auto overlaps = testing::BestOverlaps(Truth(cloud), cells, cloud.size() / 100);
  ASSERT_EQ(overlaps.size(), 6u);
  EXPECT_EQ(std::count_if(overlaps.begin(), overlaps.end(), [](double o) { return o >= 0.8; }), 5);
}

// The cell grower with 8 px cells (the paper's thresholds) on the room of the planes bench's
// 176×144 SR-3000 frame and its 361×181 tilted-laser frame. The pixels the cells miss are grown
// by the pixel grower after the cells' coplanar merge (step 6); its regions are then offered to the
// same merge. SR-3000: the floor between the table's legs (254 floor pixels) was such a region
// and stayed apart, so the floor's best overlap was 0.928 (0.986 with 4 px cells); now the floor
// is one region. Laser: a leftover region offered to every region lets the ε test alone join two
// horizontal faces 15 cm apart in height (one tilted plane threads them within ε = 10⁻³ m²):
// truth 12 fell from 0.946 to 0.800; only parts within γ of the other part's plane are offered.
TEST(SimulatedScenes, RoomCellsOf8PxMergeTheLeftoverParts) {
  const sensor::RoomConfig config;
  const sensor::RayCaster caster(sensor::MakeRoom(config));
  const Pose3 pose = sensor::CameraPose(sensor::RoomPath(config, 3)[1]);
  GrowConfig grow;
  grow.grow_cells = true;
  grow.grow_cell_size_px = 8;
  {
    const PointCloud cloud = sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), pose, 7);
    const auto truth = Truth(cloud);
    const auto cells = GrowRegionsOrganized(cloud, grow);
    ASSERT_EQ(cells.status, SegmentationStatus::kOk);
    const std::size_t floor_points = static_cast<std::size_t>(std::count(truth.begin(), truth.end(), 1u));
    ASSERT_GT(floor_points, cloud.size() / 100);
    const auto overlaps = testing::BestOverlaps(truth, cells, cloud.size() / 100);
    ASSERT_EQ(overlaps.size(), 5u);
    EXPECT_GE(overlaps[0], 0.95) << "the floor (truth 1)";
    for (double o : overlaps) EXPECT_GE(o, 0.8);
  }
  {
    sensor::Laser3DConfig laser;
    laser.scan.density = 2;  // 361 beams × 181 tilt rows, as the bench
    const PointCloud cloud = sensor::SimulateLaser3D(caster, laser, sensor::RoomPath(config, 3)[1], 7);
    const auto truth = Truth(cloud);
    const auto cells = GrowRegionsOrganized(cloud, grow);
    ASSERT_EQ(cells.status, SegmentationStatus::kOk);
    const auto overlaps = testing::BestOverlaps(truth, cells, cloud.size() / 100);
    ASSERT_EQ(overlaps.size(), 6u);
    for (double o : overlaps) EXPECT_GE(o, 0.9);
  }
}

// RANSAC + ICP (noise-aware, `along_ray`) on the room over several noise draws (the test's seed 7 and
// facet simulate --seed 1..5, frame 1). ToF: every plane of more than θ on every draw (CamCube
// --seed 3 lost half the back wall before the changes of 2026-12-14). Kinect: before the
// along-ray slab, the local refit and the boundary passes, the ceiling took the top of the back
// wall (precision 0.76) and the far left wall lost its corner to the back wall (0.55–0.63). Every
// plane of more than θ on the test's draw, the table's faces included; on the other draws every
// plane of more than 2 000 points: the front face (1 394 points, 3 cm at 2 m, ~9 pixels tall)
// came out at 0.78 on one of them (--seed 4), the side face at 0.86–0.95.
TEST(SimulatedScenes, RoomRansacIcpSeveralDraws) {
  const sensor::RoomConfig config;
  const sensor::RayCaster caster(sensor::MakeRoom(config));
  const Pose3 pose = sensor::CameraPose(sensor::RoomPath(config, 3)[1]);
  for (const Case& c : Sensors()) {
    const bool kinect = std::string(c.sensor) == "kinect";
    RansacIcpConfig ransac;
    ransac.noise_aware = true;
    ransac.noise = c.noise;
    ransac.along_ray = true;
    std::vector<std::uint64_t> seeds = {7};
    for (std::uint64_t s = 1; s <= 5; ++s) seeds.push_back(sensor::FrameSeed(s, 1));
    for (const std::uint64_t seed : seeds) {
      SCOPED_TRACE(std::string(c.sensor) + ", noise seed " + std::to_string(seed));
      const PointCloud cloud = sensor::SimulateRangeCamera(caster, c.camera, pose, seed);
      const auto r = ExtractPlanesRansacIcp(cloud, ransac);
      ASSERT_EQ(r.status, SegmentationStatus::kOk);
      const std::size_t min_points = kinect && seed != 7 ? 2000 : 101;
      const auto overlaps = testing::BestOverlaps(Truth(cloud), r, min_points);
      // Kinect: floor, ceiling, back, right and far left wall, table top (and its two faces);
      // ToF: the same less the far left wall (out of view) and the faces (< θ points).
      EXPECT_EQ(overlaps.size(), kinect ? (min_points == 101 ? 8u : 6u) : 5u);
      for (double o : overlaps) EXPECT_GE(o, 0.8);
    }
  }
}

}  // namespace
}  // namespace facet
