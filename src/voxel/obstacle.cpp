// Seed 004 §3.5: k-means into two clusters, checked, boxes against the rectangle ahead.
#include "facet/voxel/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"

namespace facet::voxel {
namespace {

bool InRectangle(const Eigen::Vector3d& p, const ObstacleConfig& c) {
  return p.x() >= c.ahead_min_m && p.x() <= c.ahead_max_m && std::abs(p.y()) <= c.half_width_m;
}

// Lloyd's iterations in the x–y plane from the extreme points along y.
std::vector<int> KMeans2(const std::vector<Eigen::Vector3d>& p, std::uint32_t max_iterations,
                         std::uint32_t& iterations) {
  auto by_y = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.y() < b.y(); };
  std::array<Eigen::Vector2d, 2> centre{std::max_element(p.begin(), p.end(), by_y)->head<2>(),
                                        std::min_element(p.begin(), p.end(), by_y)->head<2>()};
  std::vector<int> label(p.size(), -1);
  for (iterations = 0; iterations < max_iterations;) {
    ++iterations;
    bool changed = false;
    std::array<Eigen::Vector2d, 2> sum{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    std::array<std::size_t, 2> count{0, 0};
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d q = p[i].head<2>();
      const int l = (q - centre[0]).squaredNorm() <= (q - centre[1]).squaredNorm() ? 0 : 1;
      changed |= l != label[i];
      label[i] = l;
      sum[l] += q;
      ++count[l];
    }
    for (int l = 0; l < 2; ++l)
      if (count[l] > 0) centre[l] = sum[l] / static_cast<double>(count[l]);
    if (!changed) break;
  }
  return label;
}

double Silhouette(const std::vector<Eigen::Vector3d>& p, const std::vector<int>& label, std::size_t samples) {
  const std::size_t stride = std::max<std::size_t>(1, p.size() / samples);
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.size(); i += stride) idx.push_back(i);
  double total = 0.0;
  std::size_t n = 0;
  for (std::size_t i : idx) {
    std::array<double, 2> sum{0, 0};
    std::array<std::size_t, 2> count{0, 0};
    for (std::size_t j : idx) {
      if (j == i) continue;
      sum[label[j]] += (p[i].head<2>() - p[j].head<2>()).norm();
      ++count[label[j]];
    }
    const int own = label[i], other = 1 - own;
    if (count[own] == 0 || count[other] == 0) continue;
    const double a = sum[own] / static_cast<double>(count[own]),
                 b = sum[other] / static_cast<double>(count[other]);
    total += std::max(a, b) > 0 ? (b - a) / std::max(a, b) : 0.0;
    ++n;
  }
  return n > 0 ? total / static_cast<double>(n) : -1.0;
}

// Gap between cluster 1 and cluster 0 along the line from centroid 1 to centroid 0.
double Separation(const std::vector<Eigen::Vector3d>& p, const std::vector<int>& label,
                  const std::array<ObstacleCluster, 2>& c) {
  Eigen::Vector2d axis = (c[0].centroid - c[1].centroid).head<2>();
  if (axis.norm() < 1e-12) return -std::numeric_limits<double>::infinity();
  axis.normalize();
  std::array<std::vector<double>, 2> proj;
  for (std::size_t i = 0; i < p.size(); ++i) proj[label[i]].push_back(p[i].head<2>().dot(axis));
  auto quantile = [](std::vector<double>& v, double q) {
    const auto at = static_cast<std::ptrdiff_t>(std::floor(q * static_cast<double>(v.size() - 1)));
    std::nth_element(v.begin(), v.begin() + at, v.end());
    return v[static_cast<std::size_t>(at)];
  };
  return quantile(proj[0], 0.05) - quantile(proj[1], 0.95);
}

}  // namespace

const char* ToString(Steering s) {
  switch (s) {
    case Steering::kStraight:
      return "straight";
    case Steering::kLeft:
      return "left";
    case Steering::kRight:
      return "right";
    case Steering::kStop:
      return "stop";
  }
  return "unknown";
}

const char* ToString(ObstacleStatus s) {
  switch (s) {
    case ObstacleStatus::kOk:
      return "ok";
    case ObstacleStatus::kNoPoints:
      return "no_points";
    case ObstacleStatus::kFewPoints:
      return "few_points";
    case ObstacleStatus::kUntrusted:
      return "untrusted";
    case ObstacleStatus::kOneSided:
      return "one_sided";
  }
  return "unknown";
}

void Validate(const ObstacleConfig& c) {
  RequireConfig("ObstacleConfig", std::isfinite(c.ahead_min_m), "ahead_min_m", c.ahead_min_m, "finite");
  RequireConfig("ObstacleConfig", c.ahead_max_m > c.ahead_min_m && std::isfinite(c.ahead_max_m),
                "ahead_max_m", c.ahead_max_m, "> ahead_min_m");
  RequireConfig("ObstacleConfig", c.half_width_m > 0 && std::isfinite(c.half_width_m), "half_width_m",
                c.half_width_m, "> 0");
  RequireConfig("ObstacleConfig", c.min_points >= 2, "min_points", static_cast<double>(c.min_points), ">= 2");
  RequireConfig("ObstacleConfig", c.min_points_inside >= 1, "min_points_inside",
                static_cast<double>(c.min_points_inside), ">= 1");
  RequireConfig("ObstacleConfig", c.min_cluster_points >= 1, "min_cluster_points",
                static_cast<double>(c.min_cluster_points), ">= 1");
  RequireConfig("ObstacleConfig", c.min_silhouette >= -1 && c.min_silhouette <= 1, "min_silhouette",
                c.min_silhouette, "in [-1, 1]");
  RequireConfig("ObstacleConfig", std::isfinite(c.min_separation_m), "min_separation_m", c.min_separation_m,
                "finite");
  RequireConfig("ObstacleConfig", c.one_side_fraction > 0.5 && c.one_side_fraction <= 1, "one_side_fraction",
                c.one_side_fraction, "in (0.5, 1]");
  RequireConfig("ObstacleConfig", c.max_iterations >= 1, "max_iterations", c.max_iterations, ">= 1");
  RequireConfig("ObstacleConfig", c.silhouette_samples >= 2, "silhouette_samples",
                static_cast<double>(c.silhouette_samples), ">= 2");
}

bool BoxCutsRectangle(const Eigen::Vector3d& min, const Eigen::Vector3d& max, const ObstacleConfig& c) {
  return min.x() <= c.ahead_max_m && max.x() >= c.ahead_min_m && min.y() <= c.half_width_m &&
         max.y() >= -c.half_width_m;
}

Steering SteerAway(bool left_cuts, bool right_cuts) {
  if (left_cuts && right_cuts) return Steering::kStop;
  if (left_cuts) return Steering::kRight;
  if (right_cuts) return Steering::kLeft;
  return Steering::kStraight;
}

ObstacleDecision DecideSteering(const std::vector<Eigen::Vector3f>& points_robot,
                                const ObstacleConfig& config) {
  Validate(config);
  ObstacleDecision d;
  std::vector<Eigen::Vector3d> p;
  p.reserve(points_robot.size());
  for (const auto& q : points_robot)
    if (q.allFinite()) p.push_back(q.cast<double>());
  for (const auto& q : p) d.points_in_rectangle += InRectangle(q, config) ? 1 : 0;
  const bool blocked = d.points_in_rectangle >= config.min_points_inside;
  if (p.empty()) return d;  // nothing close: straight
  if (p.size() < config.min_points) {
    d.status = ObstacleStatus::kFewPoints;
    d.steering = blocked ? Steering::kStop : Steering::kStraight;
    return d;
  }
  std::vector<int> label = KMeans2(p, config.max_iterations, d.iterations);
  std::array<double, 2> sum_y{0, 0};
  std::array<std::size_t, 2> count{0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) sum_y[label[i]] += p[i].y(), ++count[label[i]];
  if (count[0] > 0 && count[1] > 0 &&
      sum_y[0] / static_cast<double>(count[0]) < sum_y[1] / static_cast<double>(count[1]))
    for (int& l : label) l = 1 - l;  // cluster 0 is the left one
  for (int l = 0; l < 2; ++l) {
    ObstacleCluster& c = d.clusters[l];
    c.min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    c.max = -c.min;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    ObstacleCluster& c = d.clusters[label[i]];
    c.min = c.min.cwiseMin(p[i]);
    c.max = c.max.cwiseMax(p[i]);
    c.centroid += p[i];
    ++c.points;
    c.points_inside += InRectangle(p[i], config) ? 1 : 0;
  }
  for (auto& c : d.clusters) {
    if (c.points > 0) c.centroid /= static_cast<double>(c.points);
    c.cuts_rectangle = c.points_inside >= config.min_points_inside && BoxCutsRectangle(c.min, c.max, config);
  }
  const bool sizes_ok = std::min(d.clusters[0].points, d.clusters[1].points) >= config.min_cluster_points;
  if (sizes_ok) {
    d.silhouette = Silhouette(p, label, config.silhouette_samples);
    d.separation_m = Separation(p, label, d.clusters);
  }
  const bool split_ok =
      sizes_ok && d.silhouette >= config.min_silhouette && d.separation_m >= config.min_separation_m;
  const bool opposite = d.clusters[0].centroid.y() > 0 && d.clusters[1].centroid.y() < 0;
  if (!split_ok || !opposite) {
    // Not plants left and right: one obstacle when (nearly) every close point lies on one side.
    std::size_t left = 0;
    for (const auto& q : p) left += q.y() > 0 ? 1 : 0;
    const double f_left = static_cast<double>(left) / static_cast<double>(p.size());
    if (f_left >= config.one_side_fraction || f_left <= 1.0 - config.one_side_fraction) {
      d.status = ObstacleStatus::kOneSided;
      d.steering = blocked ? (f_left >= 0.5 ? Steering::kRight : Steering::kLeft) : Steering::kStraight;
      return d;
    }
    d.status = ObstacleStatus::kUntrusted;
    d.steering = blocked ? Steering::kStop : Steering::kStraight;
    return d;
  }
  d.status = ObstacleStatus::kOk;
  d.steering = SteerAway(d.clusters[0].cuts_rectangle, d.clusters[1].cuts_rectangle);
  // Safety: points inside the rectangle always lie in a box that cuts it, so never straight here.
  if (blocked && d.steering == Steering::kStraight) d.steering = Steering::kStop;
  return d;
}

}  // namespace facet::voxel
