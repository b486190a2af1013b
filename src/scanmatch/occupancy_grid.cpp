#include "facet/scanmatch/occupancy_grid.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace facet::scanmatch {

void Validate(const OccupancyGridConfig& config) {
  const auto fail = [](const char* field, double value, const char* rule) {
    throw std::invalid_argument(std::string("OccupancyGridConfig.") + field + " must be " + rule + ", got " +
                                std::to_string(value));
  };
  if (!(config.resolution_m > 0.0 && config.resolution_m <= 10.0)) fail("resolution_m", config.resolution_m, "in (0, 10]");
  if (!(config.hit_log_odds > 0.0)) fail("hit_log_odds", config.hit_log_odds, "> 0");
  if (!(config.miss_log_odds < 0.0)) fail("miss_log_odds", config.miss_log_odds, "< 0");
  if (!(config.free_thresh > 0.0 && config.free_thresh < config.occupied_thresh))
    fail("free_thresh", config.free_thresh, "in (0, occupied_thresh)");
  if (!(config.occupied_thresh < 1.0)) fail("occupied_thresh", config.occupied_thresh, "< 1");
  if (config.max_cells == 0) fail("max_cells", 0.0, "> 0");
}

OccupancyGrid BuildOccupancyGrid(const std::vector<WorldScan>& scans, const OccupancyGridConfig& config) {
  Validate(config);
  OccupancyGrid grid;
  grid.resolution_m = config.resolution_m;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  for (const WorldScan& s : scans) {
    if (s.points_world.empty()) continue;
    lo = lo.cwiseMin(s.origin_world);
    hi = hi.cwiseMax(s.origin_world);
    for (const auto& p : s.points_world) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (!(lo.x() <= hi.x()) || !lo.allFinite() || !hi.allFinite()) return grid;
  lo.array() -= 2.0 * config.resolution_m;
  hi.array() += 2.0 * config.resolution_m;
  const double w = std::ceil((hi.x() - lo.x()) / config.resolution_m);
  const double h = std::ceil((hi.y() - lo.y()) / config.resolution_m);
  if (w * h > double(config.max_cells)) {
    grid.status = GridStatus::kTooLarge;
    return grid;
  }
  grid.width = int(w);
  grid.height = int(h);
  grid.origin_world = lo;
  grid.log_odds.assign(std::size_t(grid.width) * grid.height, 0.0f);
  const auto cell = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(int(std::floor((p.x() - lo.x()) / config.resolution_m)),
                           int(std::floor((p.y() - lo.y()) / config.resolution_m)));
  };
  const auto at = [&](int x, int y) -> float& { return grid.log_odds[std::size_t(y) * grid.width + x]; };
  for (const WorldScan& s : scans) {
    const Eigen::Vector2i o = cell(s.origin_world);
    for (const auto& p : s.points_world) {
      const Eigen::Vector2i c = cell(p);
      int x = o.x(), y = o.y();
      const int dx = std::abs(c.x() - x), dy = -std::abs(c.y() - y);
      const int sx = x < c.x() ? 1 : -1, sy = y < c.y() ? 1 : -1;
      int err = dx + dy;
      while (x != c.x() || y != c.y()) {  // Bresenham, the return's cell excluded
        at(x, y) += float(config.miss_log_odds);
        const int e2 = 2 * err;
        if (e2 >= dy) {
          err += dy;
          x += sx;
        }
        if (e2 <= dx) {
          err += dx;
          y += sy;
        }
      }
      at(c.x(), c.y()) += float(config.hit_log_odds);
    }
  }
  grid.status = GridStatus::kOk;
  return grid;
}

std::vector<std::uint8_t> MapImage(const OccupancyGrid& grid, const OccupancyGridConfig& config) {
  std::vector<std::uint8_t> image(grid.log_odds.size(), 205);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const float l = grid.log_odds[std::size_t(y) * grid.width + x];
      if (l == 0.0f) continue;  // never observed
      const double p = 1.0 - 1.0 / (1.0 + std::exp(double(l)));
      std::uint8_t& px = image[std::size_t(grid.height - 1 - y) * grid.width + x];
      px = p > config.occupied_thresh ? 0 : p < config.free_thresh ? 254 : 205;
    }
  }
  return image;
}

}  // namespace facet::scanmatch
