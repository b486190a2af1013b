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

constexpr double kLineMaxFlatness = 0.1;  // a cell block's scatter across / along its line, at most

/// Returns' first and second moments (grid-local metres).
struct Moments {
  double n = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
  void Add(const Eigen::Vector2d& p) {
    n += 1;
    x += p.x();
    y += p.y();
    xx += p.x() * p.x();
    xy += p.x() * p.y();
    yy += p.y() * p.y();
  }
  void Add(const Moments& o) {
    n += o.n;
    x += o.x;
    y += o.y;
    xx += o.xx;
    xy += o.xy;
    yy += o.yy;
  }
};

/// The segment fitted to a block's returns: through their mean along their principal direction,
/// ±√3 σ along it (the extent of evenly spread points). False with fewer than 3 returns or a
/// scatter that is not flat (a corner, clutter).
bool FitSegment(const Moments& m, Eigen::Vector2d& a, Eigen::Vector2d& b) {
  if (m.n < 3) return false;
  const Eigen::Vector2d mean(m.x / m.n, m.y / m.n);
  const double cxx = m.xx / m.n - mean.x() * mean.x(), cxy = m.xy / m.n - mean.x() * mean.y();
  const double cyy = m.yy / m.n - mean.y() * mean.y();
  // Closed-form eigen decomposition of the 2×2 covariance.
  const double half_trace = 0.5 * (cxx + cyy);
  const double disc = std::sqrt(std::max(half_trace * half_trace - (cxx * cyy - cxy * cxy), 0.0));
  const double big = half_trace + disc, small = std::max(half_trace - disc, 0.0);
  if (!(big > 0.0) || small > kLineMaxFlatness * big) return false;
  Eigen::Vector2d t = std::abs(cxy) > 1e-30 * big ? Eigen::Vector2d(big - cyy, cxy)
                                                  : (cxx >= cyy ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1));
  t *= std::sqrt(3.0 * big) / t.norm();
  a = mean - t;
  b = mean + t;
  return true;
}

/// Closest point to c on the segment [a, b].
Eigen::Vector2d ClosestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  return a + std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

}  // namespace

void LikelihoodField::StampSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, std::vector<double>& best) {
  // Cells whose centres may lie within the reach of the segment.
  const double reach = LineReach();
  const Eigen::Vector2d lo = a.cwiseMin(b).array() - reach, hi = a.cwiseMax(b).array() + reach;
  const int x0 = std::max(int(std::floor(lo.x() * inv_resolution_ - 0.5)), 0);
  const int y0 = std::max(int(std::floor(lo.y() * inv_resolution_ - 0.5)), 0);
  const int x1 = std::min(int(std::ceil(hi.x() * inv_resolution_ - 0.5)), width_ - 1);
  const int y1 = std::min(int(std::ceil(hi.y() * inv_resolution_ - 0.5)), height_ - 1);
  const Eigen::Vector2d along = b - a;
  const Eigen::Vector2d normal =
      along.squaredNorm() > 0.0 ? Eigen::Vector2d(-along.y(), along.x()).normalized() : Eigen::Vector2d(1.0, 0.0);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d c((x + 0.5) * resolution_, (y + 0.5) * resolution_);
      const Eigen::Vector2d q = ClosestOnSegment(a, b, c);
      const double d2 = (c - q).squaredNorm();
      const std::size_t k = std::size_t(y) * width_ + x;
      if (d2 >= best[k]) continue;
      best[k] = d2;
      // The line through q whose normal points at the centre: the segment's normal beside it,
      // radial beyond its ends (there the distance to the end point).
      const Eigen::Vector2d n = d2 > 1e-18 ? Eigen::Vector2d((c - q) / std::sqrt(d2)) : normal;
      lines_[k] = Line{float(n.x()), float(n.y()), float(n.dot(q))};
    }
}

void LikelihoodField::BuildSubCell(const std::vector<WorldScan>& scans) {
  const std::size_t cells = std::size_t(width_) * height_;
  lines_.assign(cells, Line{0.0f, 0.0f, float(-max_distance_)});
  // Lines reach one cell diagonal beyond the fall-off, so that all four corners of a point
  // within the fall-off of a wall carry the wall's line (the lookup caps each at max_distance).
  std::vector<double> best(cells, LineReach() * LineReach());
  // Moments of the returns per occupied cell (slot[k] indexes `moments`).
  std::vector<int> slot(cells, -1);
  std::vector<Moments> moments;
  std::vector<std::size_t> occupied;
  const auto cell_of = [this](const Eigen::Vector2d& local) {
    return std::size_t(int(local.y() * inv_resolution_)) * width_ + std::size_t(int(local.x() * inv_resolution_));
  };
  for (const WorldScan& s : scans)
    for (const auto& p : s.points_world) {
      const Eigen::Vector2d local = p - origin_;
      const std::size_t k = cell_of(local);
      if (slot[k] < 0) {
        slot[k] = int(moments.size());
        moments.emplace_back();
        occupied.push_back(k);
      }
      moments[std::size_t(slot[k])].Add(local);
    }
  // One segment per occupied cell, fitted to the returns of its 3×3 block; the returns of cells
  // whose block is not a line count as points.
  std::vector<unsigned char> as_points(moments.size(), 0);
  for (std::size_t i = 0; i < occupied.size(); ++i) {
    const int cx = int(occupied[i] % std::size_t(width_)), cy = int(occupied[i] / std::size_t(width_));
    Moments block;
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, height_ - 1); ++y)
      for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, width_ - 1); ++x) {
        const int j = slot[std::size_t(y) * width_ + x];
        if (j >= 0) block.Add(moments[std::size_t(j)]);
      }
    Eigen::Vector2d a, b;
    if (FitSegment(block, a, b))
      StampSegment(a, b, best);
    else
      as_points[i] = 1;
  }
  for (const WorldScan& s : scans)
    for (const auto& p : s.points_world) {
      const Eigen::Vector2d local = p - origin_;
      if (as_points[std::size_t(slot[cell_of(local)])]) StampSegment(local, local, best);
    }
  cells_.assign(cells, 0.0f);
  const double fall_off2 = max_distance_ * max_distance_;
  for (std::size_t k = 0; k < cells; ++k)
    if (best[k] < fall_off2) cells_[k] = float(1.0 - std::sqrt(best[k]) * inv_max_distance_);
}

LikelihoodField::Line LikelihoodField::LineOf(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return Line{0.0f, 0.0f, float(-(1.0 - outside_) * max_distance_)};
  return lines_[std::size_t(iy) * width_ + ix];
}

LikelihoodField::LikelihoodField(const std::vector<WorldScan>& scans, const LikelihoodFieldConfig& config) {
  Validate(config);
  resolution_ = config.resolution_m;
  inv_resolution_ = 1.0 / resolution_;
  max_distance_ = config.max_distance_m;
  inv_max_distance_ = 1.0 / max_distance_;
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
  if (config.sub_cell && !config.occluded_high) {
    BuildSubCell(scans);
    status_ = FieldStatus::kOk;
    return;
  }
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
    // Coarser levels only have to bring the match within reach of the next finer one: the
    // cell-centre field does that, and is cheaper to build and to look up.
    c.sub_cell = false;
    c.resolution_m *= 2.0;
    c.max_distance_m *= 2.0;
  }
  return pyramid;
}

}  // namespace facet::scanmatch
