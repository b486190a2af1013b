#include "facet/sensor/scenes.hpp"

#include <gtest/gtest.h>

#include "facet/sensor/ray_caster.hpp"

namespace facet::sensor {
namespace {

using V3 = Eigen::Vector3d;

TEST(RoomScene, DoorIsOpenToTheFloorAndWallsAreLabelled) {
  const RoomConfig config;
  const RayCaster caster(MakeRoom(config));
  const double L = config.length_m, yc = config.door_center_y_m;
  // Through the door at several heights down to the floor: nothing behind it.
  for (const double z : {0.05, 0.5, 1.0, 1.9}) EXPECT_FALSE(caster.Cast(V3(1, yc, z), V3::UnitX()).hit) << z;
  // Above the lintel and beside the door: the door wall (plane/object 4) at x = L.
  for (const V3& target : {V3(L, yc, 2.3), V3(L, yc - 0.6, 1.0), V3(L, yc + 0.6, 1.0)}) {
    const V3 origin(1, yc, 1.0);
    const Hit hit = caster.Cast(origin, target - origin);
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.range_m, (target - origin).norm(), 1e-9);
    EXPECT_EQ(hit.labels.plane_id, 4u);
    EXPECT_EQ(hit.labels.object_id, 4u);
  }
  const Hit floor = caster.Cast(V3(1, 1, 1), -V3::UnitZ());
  ASSERT_TRUE(floor.hit);
  EXPECT_NEAR(floor.range_m, 1.0, 1e-12);
  EXPECT_EQ(floor.labels.plane_id, 1u);
  const Hit ceiling = caster.Cast(V3(1, 1, 1), V3::UnitZ());
  ASSERT_TRUE(ceiling.hit);
  EXPECT_NEAR(ceiling.range_m, config.height_m - 1.0, 1e-12);
  EXPECT_EQ(ceiling.labels.plane_id, 2u);
  // The window of wall 6 is a hole; beside it the wall.
  EXPECT_FALSE(caster.Cast(V3(0.45 * L, 1, 1.4), V3::UnitY()).hit);
  const Hit wall6 = caster.Cast(V3(0.2 * L, 1, 1.4), V3::UnitY());
  ASSERT_TRUE(wall6.hit);
  EXPECT_EQ(wall6.labels.plane_id, 6u);
  // Table: the top (object 8, class 1) from above, a leg (class 2) from the side.
  const double tx0 = 0.5 * L, ty1 = config.width_m - 0.8;
  const Hit top = caster.Cast(V3(tx0 + 0.6, ty1 - 0.4, 2), -V3::UnitZ());
  ASSERT_TRUE(top.hit);
  EXPECT_NEAR(top.range_m, 2 - 0.75, 1e-12);
  EXPECT_EQ(top.labels.object_id, 8u);
  EXPECT_EQ(top.labels.plane_id, 18u);  // +z face of the top (13 + 5)
  const Hit leg = caster.Cast(V3(tx0 + 0.05, 1.0, 0.3), V3::UnitY());
  ASSERT_TRUE(leg.hit);
  EXPECT_EQ(leg.labels.object_id, 8u);
  EXPECT_EQ(leg.labels.surface_class, SurfaceClass::kLinear);
  EXPECT_EQ(leg.labels.plane_id, 0u);
}

TEST(CorridorScene, OpenDoorsAreGapsClosedDoorsAreRecessed) {
  const CorridorConfig config;
  const RayCaster caster(MakeCorridor(config));
  const double hw = 0.5 * config.width_m;
  // Door 0 (x = 2.5, left, open) and door 1 (x = 7.5, right, open): nothing behind.
  EXPECT_FALSE(caster.Cast(V3(2.5, 0, 1), V3::UnitY()).hit);
  EXPECT_FALSE(caster.Cast(V3(7.5, 0, 1), -V3::UnitY()).hit);
  // Door 2 (x = 12.5, left, closed): the leaf, recessed behind the wall plane.
  const Hit leaf = caster.Cast(V3(12.5, 0, 1), V3::UnitY());
  ASSERT_TRUE(leaf.hit);
  EXPECT_NEAR(leaf.range_m, hw + config.door_recess_m, 1e-12);
  EXPECT_EQ(leaf.labels.object_id, 9u);
  EXPECT_GE(leaf.labels.plane_id, 7u);
  const Hit wall = caster.Cast(V3(5, 0, 1), V3::UnitY());
  ASSERT_TRUE(wall.hit);
  EXPECT_NEAR(wall.range_m, hw, 1e-12);
  EXPECT_EQ(wall.labels.plane_id, 5u);
  const Hit end = caster.Cast(V3(5, 0, 1), V3::UnitX());
  ASSERT_TRUE(end.hit);
  EXPECT_NEAR(end.range_m, config.length_m - 5, 1e-12);
  EXPECT_EQ(end.labels.plane_id, 4u);
}

TEST(FieldRowsScene, GroundFollowsTheHeightFieldAndPlantsAreVegetation) {
  const FieldRowsConfig config;
  const Scene scene = MakeFieldRows(config);
  const RayCaster caster(scene);
  // Between the rows, straight down: the ground, within the chord error of the triangles.
  for (const double x : {0.7, 3.3, 10.1}) {
    const Hit ground = caster.Cast(V3(x, 0, 5), -V3::UnitZ());
    ASSERT_TRUE(ground.hit);
    EXPECT_EQ(ground.labels.surface_class, SurfaceClass::kSurface);
    EXPECT_EQ(ground.labels.object_id, 1u);
    EXPECT_NEAR(5 - ground.range_m, FieldGroundHeight(config, x, 0), 0.01);
  }
  std::size_t plants = 0;
  for (const auto& c : scene.cylinders) {
    EXPECT_EQ(c.labels.surface_class, SurfaceClass::kVegetation);
    EXPECT_GE(c.labels.object_id, 2u);
    plants = std::max<std::size_t>(plants, c.labels.object_id - 1);
  }
  EXPECT_EQ(plants, config.rows * 67u);  // 20 m rows, 0.3 m apart
  // Same layout seed, same scene; another seed moves the plants.
  EXPECT_EQ(MakeFieldRows(config).spheres.front().center, scene.spheres.front().center);
  FieldRowsConfig other = config;
  other.layout_seed = 2;
  EXPECT_NE(MakeFieldRows(other).spheres.front().center, scene.spheres.front().center);
}

TEST(FieldRowsScene, FencePostsAndWiresAreLinear) {
  FieldRowsConfig config;
  config.fence_posts = 9;
  const Scene scene = MakeFieldRows(config);
  std::size_t linear = 0;
  for (const auto& c : scene.cylinders) linear += c.labels.surface_class == SurfaceClass::kLinear;
  EXPECT_EQ(linear, 2u * (9u + 2u * 8u));  // two sides: 9 posts and 2 wires per gap
  EXPECT_EQ(scene.cylinders.size() - linear, MakeFieldRows(FieldRowsConfig{}).cylinders.size());
  // A horizontal ray at 1.2 m above the ground hits the upper wire midway between two posts.
  const RayCaster caster(scene);
  const double y = 0.5 * (config.rows - 1) * config.row_spacing_m + 1.5, x = 1.25;  // posts at 0 and 2.5 m
  const double z = 0.5 * (FieldGroundHeight(config, 0.0, y) + FieldGroundHeight(config, 2.5, y)) + 1.2;
  const Hit wire = caster.Cast(V3(x, y + 5, z), -V3::UnitY());
  ASSERT_TRUE(wire.hit);
  EXPECT_EQ(wire.labels.surface_class, SurfaceClass::kLinear);
  EXPECT_NEAR(wire.range_m, 5.0 - 0.01, 0.01);
  config.fence_posts = 1001;
  EXPECT_THROW(MakeFieldRows(config), std::invalid_argument);
}

TEST(ScenePaths, SmoothLookingAheadAndCameraAxes) {
  const auto poses = CorridorPath(CorridorConfig{}, 300);
  ASSERT_EQ(poses.size(), 300u);
  EXPECT_NEAR(poses.front().translation.x(), 1.0, 1e-12);
  EXPECT_NEAR(poses.back().translation.x(), 27.0, 1e-12);  // 26 m in 299 steps < max_step_m
  // Few frames: consecutive views stay max_step_m apart along the corridor.
  const auto short_run = CorridorPath(CorridorConfig{}, 11);
  EXPECT_NEAR(short_run.back().translation.x(), 2.0, 1e-12);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    EXPECT_LT(TranslationDistanceBetween(poses[i - 1], poses[i]), 0.11);
    EXPECT_LT(RotationAngleBetween(poses[i - 1], poses[i]), 0.05);
    // Looking ahead: the body x axis points down the corridor.
    EXPECT_GT((poses[i].rotation * V3::UnitX()).x(), 0.9);
  }
  const Pose3 camera = CameraPose(poses.front());
  EXPECT_TRUE((camera.rotation * V3::UnitZ()).isApprox(poses.front().rotation * V3::UnitX(), 1e-12));
  EXPECT_TRUE((camera.rotation * V3::UnitY()).isApprox(-V3::UnitZ(), 1e-12));
  EXPECT_EQ(ThreeWallsPath(ThreeWallsConfig{}, 1).front().translation, V3::Zero());
  const auto field = FieldRowsPath(FieldRowsConfig{}, 2);
  EXPECT_LT((field.front().rotation * V3::UnitX()).z(), -0.4);  // pitched down 30°
}

TEST(SceneConfigs, ValidateNamesTheField) {
  RoomConfig room;
  room.door_width_m = -1;
  EXPECT_THROW(MakeRoom(room), std::invalid_argument);
  CorridorConfig corridor;
  corridor.length_m = 3;
  try {
    MakeCorridor(corridor);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CorridorConfig.length_m"), std::string::npos) << e.what();
  }
  FieldRowsConfig field;
  field.rows = 0;
  EXPECT_THROW(MakeFieldRows(field), std::invalid_argument);
  ThreeWallsConfig walls;
  walls.distance_m = 0;
  EXPECT_THROW(MakeThreeWalls(walls), std::invalid_argument);
}

}  // namespace
}  // namespace facet::sensor
