#include "facet/scanmatch/occupancy_grid.hpp"

#include "facet/core/validate.hpp"
#include "grid_ray.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace facet::scanmatch {

void Validate(const OccupancyGridConfig& config) {
  const char* n = "OccupancyGridConfig";
  RequireConfig(n, config.resolution_m > 0.0 && config.resolution_m <= 10.0, "resolution_m", config.resolution_m,
                "in (0, 10]");
  RequireConfig(n, config.hit_log_odds > 0.0, "hit_log_odds", config.hit_log_odds, "> 0");
  RequireConfig(n, config.miss_log_odds < 0.0, "miss_log_odds", config.miss_log_odds, "< 0");
  RequireConfig(n, config.free_thresh > 0.0 && config.free_thresh < config.occupied_thresh, "free_thresh",
                config.free_thresh, "in (0, occupied_thresh)");
  RequireConfig(n, config.occupied_thresh < 1.0, "occupied_thresh", config.occupied_thresh, "< 1");
  RequireConfig(n, config.max_cells > 0, "max_cells", double(config.max_cells), "> 0");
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
      // The beam's cells before the return (all inside: the grid holds every origin and return).
      detail::ForEachCellOnRay(o.x(), o.y(), c.x(), c.y(), [&](int x, int y) { at(x, y) += float(config.miss_log_odds); });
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
