#include "sim_scans.hpp"

#include <cmath>
#include <numbers>

#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::scanmatch::test {

std::vector<LaserScan2D> SimulatedScans(bool corridor, std::size_t frames, bool noiseless, unsigned beams) {
  std::vector<Pose3> path;
  sensor::Scene scene;
  if (corridor) {
    const sensor::CorridorConfig c;
    scene = sensor::MakeCorridor(c);
    path = sensor::CorridorPath(c, frames);
  } else {
    const sensor::RoomConfig c;
    scene = sensor::MakeRoom(c);
    path = sensor::RoomPath(c, frames);
  }
  const sensor::RayCaster caster(std::move(scene));
  sensor::Laser2DConfig laser;
  laser.beams = beams;
  if (noiseless) laser.noise = sensor::Noiseless();
  std::vector<LaserScan2D> scans;
  for (std::size_t i = 0; i < path.size(); ++i) {
    sensor::Laser2DFrame f = sensor::SimulateLaser2D(caster, laser, path[i], 1000 + i);
    f.scan.timestamp_s = 0.1 * double(i);
    scans.push_back(std::move(f.scan));
  }
  return scans;
}

namespace {

/// Scans of `scene` from each planar pose (laser at 0.5 m), 0.1 s apart.
std::vector<LaserScan2D> ScansAlong(sensor::Scene scene, const std::vector<Pose2>& path) {
  const sensor::RayCaster caster(std::move(scene));
  const sensor::Laser2DConfig laser;
  std::vector<LaserScan2D> scans;
  for (std::size_t i = 0; i < path.size(); ++i) {
    Pose3 T = Pose3::FromPose2(path[i]);
    T.translation.z() = 0.5;
    sensor::Laser2DFrame f = sensor::SimulateLaser2D(caster, laser, T, 2000 + i);
    f.scan.timestamp_s = 0.1 * double(i);
    f.scan.robot_pose = path[i];
    scans.push_back(std::move(f.scan));
  }
  return scans;
}

sensor::Box WallBox(double x0, double y0, double x1, double y1) {
  return sensor::MakeAlignedBox({x0, y0, 0.0}, {x1, y1, 2.5}, sensor::Labels{});
}

}  // namespace

std::vector<LaserScan2D> LoopCorridorScans(double loops) {
  sensor::Scene scene;
  // Outer walls (0.2 m thick) around [0, 14] × [0, 10], the block [2, 12] × [2, 8].
  scene.boxes = {WallBox(-0.2, -0.2, 14.2, 0.0), WallBox(-0.2, 10.0, 14.2, 10.2), WallBox(-0.2, 0.0, 0.0, 10.0),
                 WallBox(14.0, 0.0, 14.2, 10.0), WallBox(2.0, 2.0, 12.0, 8.0),
                 // Clutter so that no stretch is a featureless corridor.
                 WallBox(3.0, 0.0, 3.6, 0.4), WallBox(7.5, 0.0, 7.8, 0.3), WallBox(10.0, 1.7, 10.8, 2.0),
                 WallBox(13.6, 3.0, 14.0, 3.8), WallBox(12.0, 6.0, 12.4, 6.3), WallBox(9.0, 9.5, 9.6, 10.0),
                 WallBox(5.0, 8.0, 5.5, 8.4), WallBox(2.5, 9.6, 3.0, 10.0), WallBox(0.0, 6.5, 0.3, 7.2),
                 WallBox(1.6, 3.5, 2.0, 4.2)};
  for (const double x : {5.0, 11.0}) scene.cylinders.push_back({{x, 1.7, 0.0}, {x, 1.7, 2.5}, 0.1, true, {}});
  for (const double y : {4.5}) scene.cylinders.push_back({{13.5, y, 0.0}, {13.5, y, 2.5}, 0.1, true, {}});
  // Centre line: the rectangle [1, 13] × [1, 9] with corners rounded by r.
  const double r = 0.6, a = 12.0 - 2 * r, b = 8.0 - 2 * r, arc = 0.5 * std::numbers::pi * r;
  const double perimeter = 2 * a + 2 * b + 4 * arc;
  const auto at = [&](double s) {
    s = std::fmod(s + 0.5 * a, perimeter);  // start in the middle of the bottom side
    const double sides[4] = {a, b, a, b};
    const Eigen::Vector2d starts[4] = {{1 + r, 1}, {13, 1 + r}, {13 - r, 9}, {1, 9 - r}};
    for (int k = 0; k < 4; ++k) {
      const double heading = 0.5 * std::numbers::pi * k;
      const Eigen::Vector2d dir(std::cos(heading), std::sin(heading)), left(-dir.y(), dir.x());
      if (s < sides[k]) {
        const Eigen::Vector2d p = starts[k] + s * dir;
        return Pose2(p.x(), p.y(), heading);
      }
      s -= sides[k];
      if (s < arc) {
        const Eigen::Vector2d c = starts[k] + sides[k] * dir + r * left;
        const double phi = s / r;
        const Eigen::Vector2d p = c - r * std::cos(phi) * left + r * std::sin(phi) * dir;
        return Pose2(p.x(), p.y(), WrapAngle(heading + phi));
      }
      s -= arc;
    }
    return Pose2(1 + r, 1, 0);
  };
  std::vector<Pose2> path;
  for (double s = 0.0; s <= loops * perimeter; s += 0.1) path.push_back(at(s));
  return ScansAlong(std::move(scene), path);
}

std::vector<LaserScan2D> FeaturelessCorridorScans(double length_m) {
  sensor::Scene scene;
  scene.boxes = {WallBox(-40.0, -1.2, 40.0 + length_m, -1.0), WallBox(-40.0, 1.0, 40.0 + length_m, 1.2)};
  std::vector<Pose2> path;
  for (double x = 0.0; x <= length_m; x += 0.1) path.emplace_back(x, 0.0, 0.0);
  for (int k = 1; k <= 10; ++k) path.emplace_back(length_m, 0.0, WrapAngle(std::numbers::pi * k / 10.0));
  for (double x = length_m - 0.1; x >= 0.0; x -= 0.1) path.emplace_back(x, 0.0, std::numbers::pi);
  return ScansAlong(std::move(scene), path);
}

}  // namespace facet::scanmatch::test
