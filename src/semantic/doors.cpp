#include "facet/semantic/doors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "facet/core/validate.hpp"
#include "plane_cells.hpp"

namespace facet::semantic {

void Validate(const DoorConfig& c) {
  RequireConfig("DoorConfig", c.min_width_m > 0, "min_width_m", c.min_width_m, "> 0");
  RequireConfig("DoorConfig", c.max_width_m >= c.min_width_m, "max_width_m", c.max_width_m, ">= min_width_m");
  RequireConfig("DoorConfig", c.min_height_m > 0, "min_height_m", c.min_height_m, "> 0");
  RequireConfig("DoorConfig", c.max_height_m >= c.min_height_m, "max_height_m", c.max_height_m, ">= min_height_m");
  RequireConfig("DoorConfig", c.floor_tolerance_m > 0, "floor_tolerance_m", c.floor_tolerance_m, "> 0");
  RequireConfig("DoorConfig", c.cell_m > 0 && std::isfinite(c.cell_m), "cell_m", c.cell_m, "> 0");
  RequireConfig("DoorConfig", c.max_distance_m > 0, "max_distance_m", c.max_distance_m, "> 0");
  RequireConfig("DoorConfig", c.max_cells >= 1, "max_cells", static_cast<double>(c.max_cells), ">= 1");
}

namespace {

// The door gaps of one wall, whose floor lies at height `floor_h` in the wall's frame.
void FindGapsInWall(std::size_t wall, const Plane& plane, const std::vector<Eigen::Vector2d>& sh,
                    double rms, double floor_h, const Eigen::Vector3d& side_axis,
                    const Eigen::Vector3d& height_axis, const DoorConfig& config, std::vector<Door>& out) {
  const detail::CellRaster raster = detail::RasterizeOutline(sh, config.cell_m, rms, config.max_cells);
  if (raster.too_large || raster.columns == 0) return;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> low(static_cast<std::size_t>(raster.columns), inf);  // lowest covered height above floor
  for (long i = 0; i < raster.columns; ++i)
    for (long j = 0; j < raster.rows; ++j)
      if (raster.At(i, j)) {
        low[static_cast<std::size_t>(i)] = static_cast<double>(raster.first_j + j) * config.cell_m - floor_h;
        break;
      }
  const auto reaches_floor = [&](long i) { return low[static_cast<std::size_t>(i)] <= config.floor_tolerance_m; };
  long i = 0;
  while (i < raster.columns) {
    if (reaches_floor(i)) {
      ++i;
      continue;
    }
    const long start = i;
    while (i < raster.columns && !reaches_floor(i)) ++i;
    if (start == 0 || i == raster.columns) continue;  // the wall's end, not a notch
    std::vector<double> heights(low.begin() + start, low.begin() + i);
    std::nth_element(heights.begin(), heights.begin() + static_cast<long>(heights.size() / 2), heights.end());
    const double height = heights[heights.size() / 2];
    const double width = static_cast<double>(i - start) * config.cell_m;
    if (width < config.min_width_m || width > config.max_width_m || !(height >= config.min_height_m) ||
        height > config.max_height_m)
      continue;
    Door d;
    d.wall = wall;
    d.width_m = width;
    d.height_m = height;
    const double s = 0.5 * static_cast<double>(2 * raster.first_i + start + i) * config.cell_m;
    d.center = -plane.d * plane.normal + s * side_axis + (floor_h + 0.5 * height) * height_axis;
    out.push_back(d);
  }
}

}  // namespace

std::vector<Door> FindDoorGaps(const std::vector<ModelPlane>& planes,
                               const std::vector<std::vector<Eigen::Vector3d>>& points, std::size_t wall_label,
                               std::size_t floor_label, const Eigen::Vector3d& up, const DoorConfig& config) {
  Validate(config);
  if (points.size() != planes.size())
    throw std::invalid_argument("FindDoorGaps: " + std::to_string(points.size()) + " point sets for " +
                                std::to_string(planes.size()) + " planes");
  if (!up.allFinite() || std::abs(up.norm() - 1.0) > 1e-6)
    throw std::invalid_argument("FindDoorGaps: up must be a unit vector");
  const ModelPlane* floor = nullptr;
  for (const ModelPlane& p : planes)
    if (p.label == floor_label && (floor == nullptr || p.points > floor->points)) floor = &p;
  std::vector<Door> doors;
  if (floor == nullptr || std::abs(floor->plane.normal.dot(up)) < 1e-3) return doors;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const ModelPlane& wall = planes[k];
    if (wall.label != wall_label) continue;
    const Eigen::Vector3d& n = wall.plane.normal;
    const Eigen::Vector3d in_plane_up = up - up.dot(n) * n;
    if (in_plane_up.norm() < 0.5) continue;  // not a vertical plane
    const Eigen::Vector3d height_axis = in_plane_up.normalized(), side_axis = n.cross(height_axis);
    std::vector<Eigen::Vector2d> sh;
    double sum_sq = 0.0;
    for (const Eigen::Vector3d& p : points[k]) {
      const double dist = wall.plane.SignedDistance(p);
      if (!(std::abs(dist) <= config.max_distance_m)) continue;
      sh.emplace_back(side_axis.dot(p), height_axis.dot(p));
      sum_sq += dist * dist;
    }
    if (sh.size() < 3) continue;
    // The floor straight below the wall's centroid, as a height in the wall's frame.
    const Eigen::Vector3d c = wall.plane.Project(wall.centroid);
    const double t = -floor->plane.SignedDistance(c) / floor->plane.normal.dot(up);
    const double floor_h = height_axis.dot(c + t * up);
    FindGapsInWall(k, wall.plane, sh, std::sqrt(sum_sq / static_cast<double>(sh.size())), floor_h, side_axis,
                   height_axis, config, doors);
  }
  return doors;
}

}  // namespace facet::semantic
