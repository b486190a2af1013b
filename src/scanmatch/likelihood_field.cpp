#include "facet/scanmatch/likelihood_field.hpp"

#include "facet/core/validate.hpp"
#include "grid_ray.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace facet::scanmatch {

void Validate(const LikelihoodFieldConfig& config) {
  const char* n = "LikelihoodFieldConfig";
  RequireConfig(n, config.resolution_m > 0.0 && config.resolution_m <= 10.0, "resolution_m", config.resolution_m,
                "in (0, 10]");
  RequireConfig(n, config.max_distance_m > 0.0, "max_distance_m", config.max_distance_m, "> 0");
  RequireConfig(n, config.margin_m >= 0.0, "margin_m", config.margin_m, ">= 0");
  RequireConfig(n, config.max_cells > 0, "max_cells", double(config.max_cells), "> 0");
  RequireConfig(n, config.outside_value >= 0.0 && config.outside_value <= 1.0, "outside_value", config.outside_value,
                "in [0, 1]");
}

namespace {

/// Marks every cell on the segment from cell a to cell b, b excluded.
void MarkRay(int x0, int y0, int x1, int y1, int width, int height, std::vector<unsigned char>& free) {
  detail::ForEachCellOnRay(x0, y0, x1, y1, [&](int x, int y) {
    if (x >= 0 && y >= 0 && x < width && y < height) free[std::size_t(y) * width + x] = 1;
  });
}

}  // namespace

LikelihoodField::LikelihoodField(const std::vector<WorldScan>& scans, const LikelihoodFieldConfig& config) {
  Validate(config);
  resolution_ = config.resolution_m;
  inv_resolution_ = 1.0 / resolution_;
  max_distance_ = config.max_distance_m;
  outside_ = config.outside_value;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  std::size_t n_points = 0;
  for (const WorldScan& s : scans) {
    if (s.points_world.empty()) continue;
    lo = lo.cwiseMin(s.origin_world);
    hi = hi.cwiseMax(s.origin_world);
    for (const auto& p : s.points_world) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    n_points += s.points_world.size();
  }
  if (n_points == 0 || !lo.allFinite() || !hi.allFinite()) return;
  const double border = config.margin_m + config.max_distance_m;
  lo.array() -= border;
  hi.array() += border;
  const double w = std::ceil((hi.x() - lo.x()) / resolution_), h = std::ceil((hi.y() - lo.y()) / resolution_);
  if (w * h > double(config.max_cells)) {
    status_ = FieldStatus::kTooLarge;
    return;
  }
  width_ = int(w);
  height_ = int(h);
  origin_ = lo;
  const std::size_t cells = std::size_t(width_) * height_;
  const auto cell_of = [this](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(int(std::floor((p.x() - origin_.x()) / resolution_)),
                           int(std::floor((p.y() - origin_.y()) / resolution_)));
  };
  const double reach_cells = config.max_distance_m / resolution_;  // the fall-off in cells
  const int reach = int(std::ceil(reach_cells));
  if (!config.occluded_high && reach <= 4) {
    // Truncated: only cells within the fall-off of an occupied cell are nonzero, so stamping a
    // (2·reach + 1)² kernel of 1 − d/max_distance around each occupied cell (keeping the
    // largest value) gives the distance transform's field exactly, in O(occupied) instead of
    // O(cells) (the pyramids keep the fall-off at 2 cells on every level).
    cells_.assign(cells, 0.0f);
    std::vector<float> kernel;
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx)
        kernel.push_back(float(std::max(0.0, 1.0 - std::hypot(dx, dy) / reach_cells)));
    std::vector<unsigned char> occupied(cells, 0);
    for (const WorldScan& s : scans)
      for (const auto& p : s.points_world) {
        const Eigen::Vector2i c = cell_of(p);
        unsigned char& o = occupied[std::size_t(c.y()) * width_ + c.x()];
        if (o) continue;
        o = 1;
        const int x0 = std::max(c.x() - reach, 0), x1 = std::min(c.x() + reach, width_ - 1);
        const int y0 = std::max(c.y() - reach, 0), y1 = std::min(c.y() + reach, height_ - 1);
        for (int y = y0; y <= y1; ++y) {
          const float* k = kernel.data() + std::size_t(y - c.y() + reach) * (2 * reach + 1) + (x0 - c.x() + reach);
          float* row = cells_.data() + std::size_t(y) * width_;
          for (int x = x0; x <= x1; ++x, ++k) row[x] = std::max(row[x], *k);
        }
      }
    status_ = FieldStatus::kOk;
    return;
  }
  std::vector<unsigned char> occupied(cells, 0), free(cells, 0);
  for (const WorldScan& s : scans) {
    const Eigen::Vector2i o = cell_of(s.origin_world);
    for (const auto& p : s.points_world) {
      const Eigen::Vector2i c = cell_of(p);
      occupied[std::size_t(c.y()) * width_ + c.x()] = 1;
      if (config.occluded_high) MarkRay(o.x(), o.y(), c.x(), c.y(), width_, height_, free);
    }
  }
  std::vector<unsigned char> obstacle(cells);
  for (std::size_t i = 0; i < cells; ++i) obstacle[i] = occupied[i] || (config.occluded_high && !free[i]);
  const std::vector<double> d2 = SquaredDistanceTransform(obstacle, width_, height_);
  cells_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i)
    cells_[i] = float(std::max(0.0, 1.0 - std::sqrt(d2[i]) * resolution_ / config.max_distance_m));
  status_ = FieldStatus::kOk;
}

double LikelihoodField::Cell(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return outside_;
  return cells_[std::size_t(iy) * width_ + ix];
}

double LikelihoodField::Value(const Eigen::Vector2d& p_world, Eigen::Vector2d* gradient) const {
  double dx, dy;
  const double v = ValueAndGradient(p_world.x(), p_world.y(), dx, dy);
  if (gradient) *gradient = {dx, dy};
  return v;
}

FieldPyramid BuildFieldPyramid(const std::vector<WorldScan>& scans, const LikelihoodFieldConfig& finest, int levels) {
  if (levels < 1 || levels > 8) throw std::invalid_argument("BuildFieldPyramid: levels must be in 1..8, got " + std::to_string(levels));
  FieldPyramid pyramid;
  LikelihoodFieldConfig c = finest;
  for (int k = 0; k < levels; ++k) {
    pyramid.levels.emplace_back(scans, c);
    c.resolution_m *= 2.0;
    c.max_distance_m *= 2.0;
  }
  return pyramid;
}

}  // namespace facet::scanmatch
