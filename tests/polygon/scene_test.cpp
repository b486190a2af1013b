// The polygon stage alone on simulated scenes: ground-truth labels in, outlines out.
#include <gtest/gtest.h>

#include "facet/polygon/outline.hpp"
#include "scene_support.hpp"

namespace facet::polygon {
namespace {

// Sutherland–Hodgman: the part of a planar 3D polygon with n·x >= 0 for every half-space n.
std::vector<Eigen::Vector3d> Clip(std::vector<Eigen::Vector3d> poly, const std::vector<Eigen::Vector3d>& normals) {
  for (const Eigen::Vector3d& n : normals) {
    std::vector<Eigen::Vector3d> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector3d& a = poly[i];
      const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
      const double da = n.dot(a), db = n.dot(b);
      if (da >= 0) out.push_back(a);
      if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    poly = std::move(out);
  }
  return poly;
}

double Area3(const std::vector<Eigen::Vector3d>& poly) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) s += poly[i].cross(poly[(i + 1) % poly.size()]);
  return 0.5 * s.norm();
}

std::map<std::uint32_t, double> OutlineAreas(const OutlineResult& r) {
  std::map<std::uint32_t, double> a;
  for (const PlanarPolygon& p : r.AllPolygons()) {
    EXPECT_TRUE(IsValid(p.polygon)) << ToString(FindDefect(p.polygon));
    a[p.plane_id] += Area(p.polygon);
  }
  return a;
}

// Seed 000's three walls, noiseless, at twice the SR-3000 resolution: each wall's visible part
// is its rectangle clipped by the view frustum, exactly.
TEST(SceneOutlines, ThreeWallsAreasWithinTwoPercentOfTheFrustumClippedWalls) {
  sensor::ThreeWallsConfig walls;
  walls.width_m = 2.0;  // side walls wide enough in the image for 2 % at pixel resolution
  const sensor::Scene scene = sensor::MakeThreeWalls(walls);
  sensor::RangeCameraConfig camera = sensor::Sr3000Camera();
  camera.noise = sensor::Noiseless();
  camera.density = 2;
  const Pose3 body = sensor::ThreeWallsPath(walls, 1)[0];
  const testing::GroundTruthFrame f = testing::Simulate(scene, body, camera);
  const OutlineResult r = ExtractOutlines(f.cloud, f.labels, f.planes);
  const auto areas = OutlineAreas(r);
  // The frustum in the world frame: planes through the four corner rays.
  const CameraIntrinsics& k = *f.cloud.intrinsics;
  const double W = k.width, H = k.height;
  const Eigen::Vector2d corners[4] = {{-0.5, -0.5}, {W - 0.5, -0.5}, {W - 0.5, H - 0.5}, {-0.5, H - 0.5}};
  std::vector<Eigen::Vector3d> rays, normals;
  for (const auto& c : corners) rays.push_back(f.T_world_sensor.rotation * k.RayThroughPixel(c.x(), c.y()));
  const Eigen::Vector3d centre = f.T_world_sensor.rotation * Eigen::Vector3d::UnitZ();
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d n = rays[i].cross(rays[(i + 1) % 4]);
    if (n.dot(centre) < 0) n = -n;
    normals.push_back(n);
  }
  const Eigen::Vector3d eye = f.T_world_sensor.translation;
  ASSERT_EQ(areas.size(), 3u);
  for (const sensor::Polygon& wall : scene.polygons) {
    std::vector<Eigen::Vector3d> ring;
    for (const Eigen::Vector2d& uv : wall.outer) ring.push_back(wall.ToWorld(uv) - eye);
    const double truth = Area3(Clip(ring, normals));
    const std::uint32_t id = wall.labels.plane_id;
    ASSERT_TRUE(areas.count(id)) << id;
    EXPECT_NEAR(areas.at(id), truth, 0.02 * truth) << "plane " << id;
  }
}

// Outlines run along the pixel edges, so every face's area is that of its pixels' footprints,
// within 2 %, down to faces of a few dozen pixels (the simplification keeps the area within 1 %).
TEST(SceneOutlines, RoomAreasMatchThePixelFootprintsAndTheDoorStaysOpen) {
  const sensor::RoomConfig config;
  const sensor::Scene scene = sensor::MakeRoom(config);
  for (const bool noisy : {false, true}) {
    sensor::RangeCameraConfig camera = sensor::Sr3000Camera();
    if (!noisy) camera.noise = sensor::Noiseless();
    const testing::GroundTruthFrame f = testing::Simulate(scene, sensor::RoomPath(config, 1)[0], camera);
    const OutlineResult r = ExtractOutlines(f.cloud, f.labels, f.planes);
    const auto areas = OutlineAreas(r);
    // Every part and hole kept (no area filters): the area of every face, however small.
    OutlineConfig all_parts;
    all_parts.min_polygon_area_m2 = 0.0;
    all_parts.min_hole_area_m2 = 0.0;
    const auto all_areas = OutlineAreas(ExtractOutlines(f.cloud, f.labels, f.planes, all_parts));
    const auto truth = testing::PixelFootprintAreas(f);
    std::size_t checked = 0;
    for (const auto& [id, t] : truth) {
      ++checked;
      ASSERT_TRUE(all_areas.count(id)) << id;
      EXPECT_NEAR(all_areas.at(id), t, 0.02 * t) << "plane " << id << " noisy " << noisy;
      // The default drops parts under 10 cm²: faces of 100 cm² or more.
      if (t >= 0.01) {
        EXPECT_NEAR(areas.at(id), t, 0.02 * t) << "plane " << id << " noisy " << noisy;
      }
    }
    EXPECT_GE(checked, 8u);
    // The door (plane 4, x = length): its centre is outside the outline, inside the convex hull.
    const Eigen::Vector3d door_world(config.length_m, config.door_center_y_m, 0.5 * config.door_height_m);
    const Eigen::Vector3d door = f.T_world_sensor.Inverse() * door_world;
    OutlineConfig convex;
    convex.method = OutlineMethod::kConvex;
    const OutlineResult hull = ExtractOutlines(f.cloud, f.labels, f.planes, convex);
    bool in_concave = false, in_convex = false;
    for (const PlanarPolygon& p : r.regions[3].polygons) in_concave |= PointInPolygon(p.polygon, p.frame.ToPlane(door));
    for (const PlanarPolygon& p : hull.regions[3].polygons) in_convex |= PointInPolygon(p.polygon, p.frame.ToPlane(door));
    EXPECT_FALSE(in_concave);
    EXPECT_TRUE(in_convex);
    ASSERT_FALSE(r.regions[3].polygons.empty());
  }
}

}  // namespace
}  // namespace facet::polygon
