#include "facet/sensor/ray_caster.hpp"

#include <gtest/gtest.h>

#include <random>

#include "facet/sensor/scenes.hpp"

namespace facet::sensor {
namespace {

using V3 = Eigen::Vector3d;

TEST(RayCaster, HitsBackWallOfThreeWallsAtItsDistance) {
  const RayCaster caster(MakeThreeWalls(ThreeWallsConfig{}));
  const Hit hit = caster.Cast(V3::Zero(), V3::UnitX());
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 4.0, 1e-12);
  EXPECT_NEAR(hit.point.x(), 4.0, 1e-12);
  EXPECT_NEAR(hit.normal.x(), -1.0, 1e-12);  // faces the ray origin
  EXPECT_EQ(hit.labels.plane_id, 1u);
  EXPECT_EQ(hit.labels.object_id, 1u);
  EXPECT_EQ(hit.labels.surface_class, SurfaceClass::kSurface);
  // Left wall (y = +1.5) along a 45° ray: range 1.5·√2.
  const Hit left = caster.Cast(V3::Zero(), V3(1, 1, 0));
  ASSERT_TRUE(left.hit);
  EXPECT_NEAR(left.range_m, 1.5 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(left.labels.plane_id, 2u);
  // Backwards there is nothing; a limited range misses the wall.
  EXPECT_FALSE(caster.Cast(V3::Zero(), -V3::UnitX()).hit);
  EXPECT_FALSE(caster.Cast(V3::Zero(), V3::UnitX(), 1e-9, 3.9).hit);
  EXPECT_FALSE(caster.Cast(V3::Zero(), V3::Zero()).hit);
}

TEST(RayCaster, BoxFacesCarryTheirOwnPlaneIds) {
  Scene scene;
  Box box = MakeAlignedBox(V3(2, -1, -1), V3(4, 1, 1), Labels{10, 3, SurfaceClass::kSurface});
  scene.boxes.push_back(box);
  // A rotated box: 90° about z maps its local +x face onto world +y.
  Box turned = MakeAlignedBox(V3(-1, 5, -1), V3(1, 7, 1), Labels{20, 4, SurfaceClass::kSurface});
  turned.T_world_box.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * 3.14159265358979323846, V3::UnitZ()));
  scene.boxes.push_back(turned);
  const RayCaster caster(scene);
  const Hit front = caster.Cast(V3::Zero(), V3::UnitX());
  ASSERT_TRUE(front.hit);
  EXPECT_NEAR(front.range_m, 2.0, 1e-12);
  EXPECT_EQ(front.labels.plane_id, 10u);  // face 0: −x
  const Hit top = caster.Cast(V3(3, 0, 5), -V3::UnitZ());
  ASSERT_TRUE(top.hit);
  EXPECT_NEAR(top.range_m, 4.0, 1e-12);
  EXPECT_EQ(top.labels.plane_id, 15u);                       // face 5: +z
  const Hit inside = caster.Cast(V3(3, 0, 0), V3::UnitX());  // from within: the exit face
  ASSERT_TRUE(inside.hit);
  EXPECT_NEAR(inside.range_m, 1.0, 1e-12);
  EXPECT_EQ(inside.labels.plane_id, 11u);
  const Hit rotated = caster.Cast(V3::Zero(), V3::UnitY());
  ASSERT_TRUE(rotated.hit);
  EXPECT_NEAR(rotated.range_m, 5.0, 1e-12);
  EXPECT_EQ(rotated.labels.plane_id, 20u);  // the world −y side is the local −x face (face 0)
  const Hit rotated_far = caster.Cast(V3(0, 10, 0), -V3::UnitY());
  ASSERT_TRUE(rotated_far.hit);
  EXPECT_NEAR(rotated_far.range_m, 3.0, 1e-12);
  EXPECT_EQ(rotated_far.labels.plane_id, 21u);  // world +y side = local +x face
}

TEST(RayCaster, CylinderSphereAndPolygonHole) {
  Scene scene;
  scene.cylinders.push_back(
      Cylinder{V3(5, 0, -1), V3(5, 0, 1), 0.5, true, Labels{0, 1, SurfaceClass::kLinear}});
  scene.spheres.push_back(Sphere{V3(0, 5, 0), 1.0, Labels{0, 2, SurfaceClass::kVegetation}});
  scene.polygons.push_back(MakePolygon({V3(-2, -2, 3), V3(2, -2, 3), V3(2, 2, 3), V3(-2, 2, 3)},
                                       Labels{7, 3, SurfaceClass::kSurface},
                                       {{V3(-1, -1, 3), V3(1, -1, 3), V3(1, 1, 3), V3(-1, 1, 3)}}));
  const RayCaster caster(scene);
  const Hit side = caster.Cast(V3::Zero(), V3::UnitX());
  ASSERT_TRUE(side.hit);
  EXPECT_NEAR(side.range_m, 4.5, 1e-12);
  EXPECT_EQ(side.labels.surface_class, SurfaceClass::kLinear);
  const Hit cap = caster.Cast(V3(5, 0.2, 4), -V3::UnitZ());
  ASSERT_TRUE(cap.hit);
  EXPECT_NEAR(cap.range_m, 3.0, 1e-12);
  EXPECT_FALSE(caster.Cast(V3(5, 0, 1.5), V3::UnitX()).hit);  // above the finite cylinder
  const Hit ball = caster.Cast(V3::Zero(), V3::UnitY());
  ASSERT_TRUE(ball.hit);
  EXPECT_NEAR(ball.range_m, 4.0, 1e-12);
  EXPECT_EQ(ball.labels.object_id, 2u);
  EXPECT_FALSE(caster.Cast(V3(0, 0, 0), V3::UnitZ()).hit);  // through the hole
  const Hit rim = caster.Cast(V3(1.5, 0, 0), V3::UnitZ());
  ASSERT_TRUE(rim.hit);
  EXPECT_NEAR(rim.range_m, 3.0, 1e-12);
  EXPECT_EQ(rim.labels.plane_id, 7u);
}

// The hierarchy returns exactly the nearest hit a brute-force scan over the primitives finds.
TEST(RayCaster, HierarchyMatchesBruteForceOracle) {
  FieldRowsConfig config;
  config.rows = 2;
  config.row_length_m = 2.0;
  const Scene scene = MakeFieldRows(config);
  const RayCaster caster(scene);
  std::vector<RayCaster> singles;
  auto add = [&singles](Scene one) { singles.emplace_back(std::move(one)); };
  for (const auto& p : scene.polygons) add(Scene{{p}, {}, {}, {}});
  for (const auto& c : scene.cylinders) add(Scene{{}, {}, {c}, {}});
  for (const auto& s : scene.spheres) add(Scene{{}, {}, {}, {s}});
  ASSERT_GT(caster.NodeCount(), 100u);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-1.0, 3.0), dir(-1.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    const V3 origin(pos(rng), 0.5 * pos(rng) - 0.5, 1.0 + 0.5 * std::abs(pos(rng)));
    const V3 d(dir(rng), dir(rng), -std::abs(dir(rng)) - 0.05);
    const Hit fast = caster.Cast(origin, d);
    Hit best;
    for (const auto& single : singles) {
      const Hit h = single.Cast(origin, d);
      if (h.hit && (!best.hit || h.range_m < best.range_m)) best = h;
    }
    ASSERT_EQ(fast.hit, best.hit) << "ray " << i;
    if (!best.hit) continue;
    ++hits;
    EXPECT_DOUBLE_EQ(fast.range_m, best.range_m) << "ray " << i;
    EXPECT_EQ(fast.labels.object_id, best.labels.object_id) << "ray " << i;
  }
  EXPECT_GT(hits, 200);
}

TEST(RayCaster, RejectsMalformedPrimitivesNamingThem) {
  Scene scene;
  scene.cylinders.push_back(Cylinder{V3::Zero(), V3::UnitZ(), 0.0, true, {}});
  try {
    const RayCaster caster(scene);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cylinders[0]"), std::string::npos) << e.what();
  }
  Scene bad_polygon;
  bad_polygon.polygons.push_back(Polygon{});  // no vertices
  EXPECT_THROW(RayCaster{bad_polygon}, std::invalid_argument);
  EXPECT_THROW(MakePolygon({V3::Zero(), V3::UnitX()}, {}), std::invalid_argument);
  EXPECT_THROW(MakePolygon({V3::Zero(), V3::UnitX(), 2 * V3::UnitX()}, {}), std::invalid_argument);
  EXPECT_FALSE(RayCaster(Scene{}).Cast(V3::Zero(), V3::UnitX()).hit);  // empty scene: no hit, no error
}

}  // namespace
}  // namespace facet::sensor
