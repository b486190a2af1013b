// The field pipeline on a simulated field-rows drive of a CamCube 2.0 (seed 004): the quality
// targets of issue 8 against the simulator's ground truth, and the bad-input statuses.
#include "facet/field/field_pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "facet/field/field_truth.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::field {
namespace {

struct Drive {
  std::vector<PointCloud> frames;
  std::vector<Pose3> poses;  // T_world_sensor
};

// `frames` frames, 10 cm apart, along the default field-rows path (noise seed 3, not the CLI's 1).
Drive SimulatedDrive(std::size_t frames) {
  Drive d;
  const sensor::FieldRowsConfig scene_config;
  const sensor::RayCaster caster(sensor::MakeFieldRows(scene_config));
  for (const Pose3& body : sensor::FieldRowsPath(scene_config, frames)) {
    d.poses.push_back(sensor::CameraPose(body));
    d.frames.push_back(sensor::SimulateRangeCamera(caster, sensor::CamCube2Camera(), d.poses.back(),
                                                   sensor::FrameSeed(3, d.frames.size())));
  }
  return d;
}

TEST(FieldPipeline, MeetsTheQualityTargetsOnSimulatedFieldRowsThroughTheRawPath) {
  const Drive drive = SimulatedDrive(30);
  const FieldPipelineConfig config;
  FieldPipeline pipeline(config);
  voxel::VoxelGrid truth_grid(config.grid);
  const CameraIntrinsics camera = sensor::IntrinsicsOf(sensor::CamCube2Camera());
  std::size_t correct = 0, unsafe = 0, saw_obstacle = 0;
  for (std::size_t i = 0; i < drive.frames.size(); ++i) {
    const FrameTruth truth = TruthOfFrame(drive.frames[i], drive.poses[i], config);
    truth_grid.InsertWorld(truth.plant_points_world);
    // decode → filter → register → voxel → obstacle, from the four phase images of the frame.
    const sensor::TofPhaseImages raw = sensor::SimulateTofRaw(drive.frames[i], sensor::TofRawConfig{}, i);
    const FrameReport r = pipeline.ProcessRaw(raw, camera, drive.poses[i]);
    ASSERT_EQ(r.status, FrameStatus::kOk) << i;
    EXPECT_GT(r.times.decode_ms, 0.0);
    correct += r.decision.steering == truth.steering ? 1 : 0;
    if (truth.plant_points_in_rectangle >= kSolidObstaclePixels) {
      ++saw_obstacle;
      unsafe += r.decision.steering == voxel::Steering::kStraight ? 1 : 0;
    }
  }
  EXPECT_GE(static_cast<double>(correct) / static_cast<double>(drive.frames.size()), 0.95);
  EXPECT_GT(saw_obstacle, 5u);  // the drive does bring plants into the rectangle
  EXPECT_EQ(unsafe, 0u);
  const FieldMaps maps = pipeline.Maps();
  const voxel::ColumnMaps truth = TruthCanopy(truth_grid, config);
  ASSERT_GT(truth.canopy_volume_m3, 0.1);
  EXPECT_NEAR(maps.columns.canopy_volume_m3 / truth.canopy_volume_m3, 1.0, 0.10);
  const HeightComparison h = CompareHeights(maps.columns, truth);
  EXPECT_GT(h.columns, 500u);
  EXPECT_LE(h.p90_abs_error_voxels, 2.0);
  EXPECT_LT(h.missed_fraction, 0.2);
}

TEST(FieldPipeline, BadPosesEmptyFramesAndBadRawFramesStopTheRobot) {
  const Drive drive = SimulatedDrive(6);
  FieldPipeline pipeline;
  PointCloud frame = drive.frames[5];
  Pose3 nan_pose = drive.poses[5];
  nan_pose.rotation.coeffs().x() = NAN;
  const FrameReport bad = pipeline.Process(frame, nan_pose);
  EXPECT_EQ(bad.status, FrameStatus::kBadPose);
  EXPECT_EQ(bad.decision.steering, voxel::Steering::kStop);
  EXPECT_EQ(pipeline.grid().size(), 0u);  // nothing entered the map
  PointCloud empty = PointCloud::Organized(204, 204);
  const FrameReport none = pipeline.Process(empty, drive.poses[5]);
  EXPECT_EQ(none.status, FrameStatus::kEmptyFrame);
  EXPECT_EQ(none.decision.steering, voxel::Steering::kStop);
  sensor::TofPhaseImages raw = sensor::SimulateTofRaw(drive.frames[5], sensor::TofRawConfig{}, 1);
  raw.m[3].resize(100);  // one phase image of another size
  const CameraIntrinsics camera = sensor::IntrinsicsOf(sensor::CamCube2Camera());
  const FrameReport mismatched = pipeline.ProcessRaw(raw, camera, drive.poses[5]);
  EXPECT_EQ(mismatched.status, FrameStatus::kDecodeFailed);
  EXPECT_EQ(mismatched.decision.steering, voxel::Steering::kStop);
  sensor::TofPhaseImages saturated = sensor::SimulateTofRaw(drive.frames[5], sensor::TofRawConfig{}, 1);
  for (auto& m : saturated.m) std::fill(m.begin(), m.end(), 65535.0f);
  const FrameReport blind = pipeline.ProcessRaw(saturated, camera, drive.poses[5]);
  EXPECT_EQ(blind.status, FrameStatus::kEmptyFrame);
  EXPECT_EQ(blind.decision.steering, voxel::Steering::kStop);
  EXPECT_TRUE(pipeline.Maps().columns.plant_keys.empty());
  // Two points kilometres apart: no dense morphology box, the map is kept as it is.
  FieldPipelineConfig config;
  bool skipped = false;
  const std::vector<voxel::VoxelKey> far{{0, 0, 0}, {40000, 40000, 10}};
  EXPECT_EQ(ApplyMapMorphology(far, config, &skipped), far);
  EXPECT_TRUE(skipped);
}

// Poses from ICP: the first usable given pose anchors the chain (a NaN one before it is a bad
// pose), later given poses are not read (NaN there changes nothing), and the chained poses stay
// within a few centimetres of the truth over a short drive.
TEST(FieldPipeline, IcpPosesAreAnchoredByTheFirstUsablePoseAndFollowTheDrive) {
  const Drive drive = SimulatedDrive(5);
  FieldPipelineConfig config;
  config.poses = PoseSource::kIcp;
  FieldPipeline pipeline(config);
  Pose3 nan_pose = drive.poses[0];
  nan_pose.translation.x() = NAN;
  PointCloud first = drive.frames[0];
  const FrameReport unanchored = pipeline.Process(first, nan_pose);
  EXPECT_EQ(unanchored.status, FrameStatus::kBadPose);
  EXPECT_EQ(unanchored.decision.steering, voxel::Steering::kStop);
  EXPECT_FALSE(unanchored.icp.has_value());
  for (std::size_t i = 1; i < drive.frames.size(); ++i) {
    PointCloud frame = drive.frames[i];
    const FrameReport r = pipeline.Process(frame, i <= 1 ? drive.poses[i] : nan_pose);
    ASSERT_EQ(r.status, FrameStatus::kOk) << i;
    EXPECT_EQ(r.icp.has_value(), i > 1) << i;
    if (r.icp) {
      EXPECT_EQ(*r.icp, registration::IcpStatus::kConverged) << i;
    }
    EXPECT_LT((r.T_world_sensor.translation - drive.poses[i].translation).norm(), 0.03) << i;
  }
}

TEST(FieldPipeline, LevelFrameLooksAlongTheHeadingWithZUp) {
  const Pose3 camera = sensor::CameraPose(sensor::FieldRowsPath(sensor::FieldRowsConfig{}, 1)[0]);
  const Pose3 level = LevelFrame(camera);
  const Eigen::Matrix3d R = level.rotation.toRotationMatrix();
  EXPECT_NEAR(R.col(2).z(), 1.0, 1e-9);
  EXPECT_NEAR(R.col(0).x(), 1.0, 1e-6);  // the path starts along +x
  EXPECT_FALSE(HasSimulatorTruth(PointCloud::Unorganized(2)));
}

}  // namespace
}  // namespace facet::field
