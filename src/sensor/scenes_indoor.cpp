#include <cmath>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"
#include "facet/sensor/scenes.hpp"

namespace facet::sensor {
namespace {

using V3 = Eigen::Vector3d;

Labels Surface(std::uint32_t plane_id, std::uint32_t object_id) {
  return Labels{plane_id, object_id, SurfaceClass::kSurface};
}

}  // namespace

void Validate(const ThreeWallsConfig& c) {
  RequireConfig("ThreeWallsConfig", c.distance_m > 0 && std::isfinite(c.distance_m), "distance_m",
                c.distance_m, "> 0");
  RequireConfig("ThreeWallsConfig", c.width_m > 0 && std::isfinite(c.width_m), "width_m", c.width_m, "> 0");
  RequireConfig("ThreeWallsConfig", c.height_m > 0 && std::isfinite(c.height_m), "height_m", c.height_m,
                "> 0");
  RequireConfig("ThreeWallsConfig", c.travel_m >= 0 && c.travel_m < c.distance_m, "travel_m", c.travel_m,
                "in [0, distance_m)");
  RequireConfig("ThreeWallsConfig", c.max_step_m > 0 && std::isfinite(c.max_step_m), "max_step_m",
                c.max_step_m, "> 0");
}

void Validate(const RoomConfig& c) {
  const char* n = "RoomConfig";
  RequireConfig(n, c.length_m > 3.0 && std::isfinite(c.length_m), "length_m", c.length_m, "> 3");
  RequireConfig(n, c.width_m > 2.5 && std::isfinite(c.width_m), "width_m", c.width_m, "> 2.5");
  RequireConfig(n, c.door_width_m > 0, "door_width_m", c.door_width_m, "> 0");
  RequireConfig(
      n, c.door_center_y_m - 0.5 * c.door_width_m > 0 && c.door_center_y_m + 0.5 * c.door_width_m < c.width_m,
      "door_center_y_m", c.door_center_y_m, "such that the door lies inside the wall");
  RequireConfig(n, c.door_height_m > 0, "door_height_m", c.door_height_m, "> 0");
  RequireConfig(n, c.height_m > c.door_height_m && c.height_m > 1.9 && std::isfinite(c.height_m), "height_m",
                c.height_m, "> door_height_m and > 1.9");
  RequireConfig(n, c.sensor_height_m > 0 && c.sensor_height_m < c.height_m, "sensor_height_m",
                c.sensor_height_m, "in (0, height_m)");
  RequireConfig(n, c.max_step_m > 0 && std::isfinite(c.max_step_m), "max_step_m", c.max_step_m, "> 0");
}

void Validate(const CorridorConfig& c) {
  const char* n = "CorridorConfig";
  RequireConfig(n, c.door_width_m > 0, "door_width_m", c.door_width_m, "> 0");
  RequireConfig(n, c.door_spacing_m > c.door_width_m && std::isfinite(c.door_spacing_m), "door_spacing_m",
                c.door_spacing_m, "> door_width_m");
  RequireConfig(n, c.length_m > 2.0 * c.door_spacing_m && c.length_m > 4.0 && std::isfinite(c.length_m),
                "length_m", c.length_m, "> 2·door_spacing_m and > 4");
  RequireConfig(n, c.width_m > 0 && std::isfinite(c.width_m), "width_m", c.width_m, "> 0");
  RequireConfig(n, c.door_height_m > 0, "door_height_m", c.door_height_m, "> 0");
  RequireConfig(n, c.height_m > c.door_height_m && std::isfinite(c.height_m), "height_m", c.height_m,
                "> door_height_m");
  RequireConfig(n, c.door_recess_m > 0 && std::isfinite(c.door_recess_m), "door_recess_m", c.door_recess_m,
                "> 0");
  RequireConfig(n, c.sensor_height_m > 0 && c.sensor_height_m < c.height_m, "sensor_height_m",
                c.sensor_height_m, "in (0, height_m)");
  RequireConfig(n, c.max_step_m > 0 && std::isfinite(c.max_step_m), "max_step_m", c.max_step_m, "> 0");
}

Scene MakeThreeWalls(const ThreeWallsConfig& c) {
  Validate(c);
  Scene s;
  const double d = c.distance_m, hw = 0.5 * c.width_m, hh = 0.5 * c.height_m, back = -0.5;
  s.polygons.push_back(MakeRectangle(V3(d, -hw, -hh), V3(0, 2 * hw, 0), V3(0, 0, 2 * hh), Surface(1, 1)));
  s.polygons.push_back(MakeRectangle(V3(back, hw, -hh), V3(d - back, 0, 0), V3(0, 0, 2 * hh), Surface(2, 2)));
  s.polygons.push_back(
      MakeRectangle(V3(back, -hw, -hh), V3(d - back, 0, 0), V3(0, 0, 2 * hh), Surface(3, 3)));
  return s;
}

Scene MakeRoom(const RoomConfig& c) {
  Validate(c);
  Scene s;
  const double L = c.length_m, W = c.width_m, H = c.height_m;
  s.polygons.push_back(MakeRectangle(V3(0, 0, 0), V3(L, 0, 0), V3(0, W, 0), Surface(1, 1)));
  s.polygons.push_back(MakeRectangle(V3(0, 0, H), V3(L, 0, 0), V3(0, W, 0), Surface(2, 2)));
  s.polygons.push_back(MakeRectangle(V3(0, 0, 0), V3(0, W, 0), V3(0, 0, H), Surface(3, 3)));
  // Wall x = L with the open door: a concave outer ring that runs around the gap at the floor.
  const double y0 = c.door_center_y_m - 0.5 * c.door_width_m, y1 = c.door_center_y_m + 0.5 * c.door_width_m;
  const double dh = c.door_height_m;
  s.polygons.push_back(MakePolygon({V3(L, 0, 0), V3(L, y0, 0), V3(L, y0, dh), V3(L, y1, dh), V3(L, y1, 0),
                                    V3(L, W, 0), V3(L, W, H), V3(L, 0, H)},
                                   Surface(4, 4)));
  s.polygons.push_back(MakeRectangle(V3(0, 0, 0), V3(L, 0, 0), V3(0, 0, H), Surface(5, 5)));
  // Wall y = W with a window hole.
  const double wx0 = 0.35 * L, wx1 = 0.6 * L, wz0 = 1.0, wz1 = std::min(1.8, H - 0.3);
  s.polygons.push_back(MakePolygon({V3(0, W, 0), V3(L, W, 0), V3(L, W, H), V3(0, W, H)}, Surface(6, 6),
                                   {{V3(wx0, W, wz0), V3(wx1, W, wz0), V3(wx1, W, wz1), V3(wx0, W, wz1)}}));
  // A box on the floor and a table (top + four legs).
  s.boxes.push_back(
      MakeAlignedBox(V3(0.25 * L, 0.125 * W, 0), V3(0.25 * L + 0.6, 0.125 * W + 0.6, 0.6), Surface(7, 7)));
  const double tx0 = 0.5 * L, tx1 = 0.5 * L + 1.2, ty0 = W - 1.6, ty1 = W - 0.8, tz = 0.75;
  s.boxes.push_back(MakeAlignedBox(V3(tx0, ty0, tz - 0.03), V3(tx1, ty1, tz), Surface(13, 8)));
  for (const double x : {tx0 + 0.05, tx1 - 0.05})
    for (const double y : {ty0 + 0.05, ty1 - 0.05})
      s.cylinders.push_back(
          Cylinder{V3(x, y, 0), V3(x, y, tz - 0.03), 0.025, true, Labels{0, 8, SurfaceClass::kLinear}});
  return s;
}

Scene MakeCorridor(const CorridorConfig& c) {
  Validate(c);
  Scene s;
  const double L = c.length_m, hw = 0.5 * c.width_m, H = c.height_m, dh = c.door_height_m,
               r = c.door_recess_m;
  s.polygons.push_back(MakeRectangle(V3(0, -hw, 0), V3(L, 0, 0), V3(0, 2 * hw, 0), Surface(1, 1)));
  s.polygons.push_back(MakeRectangle(V3(0, -hw, H), V3(L, 0, 0), V3(0, 2 * hw, 0), Surface(2, 2)));
  s.polygons.push_back(MakeRectangle(V3(0, -hw, 0), V3(0, 2 * hw, 0), V3(0, 0, H), Surface(3, 3)));
  s.polygons.push_back(MakeRectangle(V3(L, -hw, 0), V3(0, 2 * hw, 0), V3(0, 0, H), Surface(4, 4)));
  std::vector<V3> left{V3(0, hw, 0)}, right{V3(0, -hw, 0)};
  std::uint32_t next_plane = 7;
  for (std::uint32_t k = 0;; ++k) {
    const double xc = c.door_spacing_m * (k + 0.5);
    const double x0 = xc - 0.5 * c.door_width_m, x1 = xc + 0.5 * c.door_width_m;
    if (x1 > L - 0.5) break;
    const bool on_left = k % 2 == 0;
    const double y = on_left ? hw : -hw, yb = on_left ? hw + r : -hw - r;
    auto& ring = on_left ? left : right;
    ring.insert(ring.end(), {V3(x0, y, 0), V3(x0, y, dh), V3(x1, y, dh), V3(x1, y, 0)});
    if ((k / 2) % 2 == 0) continue;  // open door: a gap with nothing behind
    const std::uint32_t object = 7 + k;
    s.polygons.push_back(
        MakeRectangle(V3(x0, yb, 0), V3(x1 - x0, 0, 0), V3(0, 0, dh), Surface(next_plane++, object)));
    s.polygons.push_back(
        MakeRectangle(V3(x0, y, 0), V3(0, yb - y, 0), V3(0, 0, dh), Surface(next_plane++, object)));
    s.polygons.push_back(
        MakeRectangle(V3(x1, y, 0), V3(0, yb - y, 0), V3(0, 0, dh), Surface(next_plane++, object)));
    s.polygons.push_back(
        MakeRectangle(V3(x0, y, dh), V3(x1 - x0, 0, 0), V3(0, yb - y, 0), Surface(next_plane++, object)));
    s.polygons.push_back(MakeRectangle(V3(x0, y, 0), V3(x1 - x0, 0, 0), V3(0, yb - y, 0), Surface(1, 1)));
  }
  left.insert(left.end(), {V3(L, hw, 0), V3(L, hw, H), V3(0, hw, H)});
  right.insert(right.end(), {V3(L, -hw, 0), V3(L, -hw, H), V3(0, -hw, H)});
  s.polygons.push_back(MakePolygon(left, Surface(5, 5)));
  s.polygons.push_back(MakePolygon(right, Surface(6, 6)));
  return s;
}

}  // namespace facet::sensor
