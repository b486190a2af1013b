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
  std::vector<unsigned char> occupied(cells, 0), free(cells, 0);
  const auto cell_of = [this](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(int(std::floor((p.x() - origin_.x()) / resolution_)),
                           int(std::floor((p.y() - origin_.y()) / resolution_)));
  };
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

double LikelihoodField::ValueAndGradient(double x_world, double y_world, double& dx, double& dy) const {
  const double u = (x_world - origin_.x()) * inv_resolution_ - 0.5;
  const double v = (y_world - origin_.y()) * inv_resolution_ - 0.5;
  dx = dy = 0.0;
  if (!(u >= -1.0 && v >= -1.0 && u <= width_ && v <= height_) || status_ != FieldStatus::kOk) return outside_;
  const int ix = int(std::floor(u)), iy = int(std::floor(v));
  const double fx = u - ix, fy = v - iy;
  double c00, c10, c01, c11;
  if (ix >= 0 && iy >= 0 && ix + 1 < width_ && iy + 1 < height_) {  // inside: no per-corner checks
    const float* row = cells_.data() + std::size_t(iy) * std::size_t(width_) + std::size_t(ix);
    c00 = row[0];
    c10 = row[1];
    c01 = row[width_];
    c11 = row[width_ + 1];
  } else {
    c00 = Cell(ix, iy);
    c10 = Cell(ix + 1, iy);
    c01 = Cell(ix, iy + 1);
    c11 = Cell(ix + 1, iy + 1);
  }
  const double ax = c10 - c00, bx = c11 - c01;
  dx = ((1.0 - fy) * ax + fy * bx) * inv_resolution_;
  dy = ((1.0 - fx) * (c01 - c00) + fx * (c11 - c10)) * inv_resolution_;
  return (1.0 - fy) * (c00 + fx * ax) + fy * (c01 + fx * bx);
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
