#include "synthetic_scene.hpp"

#include <cmath>
#include <limits>
#include <map>

namespace facet::testing {

SyntheticFrame Render(const std::vector<Rect>& rects, std::uint32_t width, std::uint32_t height,
                      double hfov_rad, const RangeNoiseModel& noise, double outlier_fraction,
                      double dropout_fraction, std::uint64_t seed) {
  SyntheticFrame f;
  f.cloud = PointCloud::Organized(width, height);
  f.truth.assign(f.cloud.size(), 0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double focal = 0.5 * width / std::tan(0.5 * hfov_rad);
  for (std::uint32_t v = 0; v < height; ++v) {
    for (std::uint32_t u = 0; u < width; ++u) {
      const Eigen::Vector3d ray =
          Eigen::Vector3d((u + 0.5 - 0.5 * width) / focal, (v + 0.5 - 0.5 * height) / focal, 1.0)
              .normalized();
      double best = std::numeric_limits<double>::infinity();
      std::uint32_t label = 0;
      for (std::size_t k = 0; k < rects.size(); ++k) {
        const Rect& r = rects[k];
        if (std::abs(ray[r.axis]) < 1e-9) continue;
        const double t = r.value / ray[r.axis];
        if (!(t > 0.0) || t >= best) continue;
        const Eigen::Vector3d p = t * ray;
        int slot = 0;
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          if (a == r.axis) continue;
          inside = inside && p[a] >= r.lo[slot] && p[a] <= r.hi[slot];
          ++slot;
        }
        if (!inside) continue;
        best = t;
        label = static_cast<std::uint32_t>(k + 1);
      }
      const double coin = unit(rng);
      const std::size_t i = f.cloud.Index(u, v);
      if (label == 0 || coin < dropout_fraction) continue;
      double range = best + noise.Sigma(best) * gauss(rng);
      if (coin < dropout_fraction + outlier_fraction) {
        range = 0.5 + 4.0 * unit(rng);
        label = 0;
      }
      f.cloud.points[i] = (range * ray).cast<float>();
      f.truth[i] = label;
    }
  }
  return f;
}

std::vector<Rect> RoomWithBox(double scale) {
  std::vector<Rect> rects;
  rects.push_back({2, 4.0, {-3.0, -2.0}, {3.0, 1.2}});  // back wall z = 4 (x, y)
  rects.push_back({0, -1.6, {-2.0, 0.0}, {1.2, 4.0}});  // left wall x = -1.6 (y, z)
  rects.push_back({1, 1.2, {-3.0, 0.0}, {3.0, 4.0}});   // floor y = 1.2 (x, z)
  rects.push_back({2, 3.0, {0.1, 0.6}, {0.9, 1.2}});    // box front z = 3 (x, y)
  rects.push_back({1, 0.6, {0.1, 3.0}, {0.9, 3.6}});    // box top y = 0.6 (x, z)
  for (Rect& r : rects) {
    r.value *= scale;
    for (int k = 0; k < 2; ++k) {
      r.lo[k] *= scale;
      r.hi[k] *= scale;
    }
  }
  return rects;
}

std::vector<double> BestOverlaps(const std::vector<std::uint32_t>& truth, const SegmentationResult& result,
                                 std::size_t min_points) {
  std::map<std::uint32_t, std::size_t> truth_size;
  std::map<std::uint32_t, std::size_t> pred_size;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> both;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] != 0) ++truth_size[truth[i]];
    if (result.labels[i] != 0) ++pred_size[result.labels[i]];
    if (truth[i] != 0 && result.labels[i] != 0) ++both[{truth[i], result.labels[i]}];
  }
  std::vector<double> out;
  for (const auto& [t, n] : truth_size) {
    if (n < min_points) continue;
    std::size_t best = 0;
    std::uint32_t best_p = 0;
    for (const auto& [key, c] : both)
      if (key.first == t && c > best) {
        best = c;
        best_p = key.second;
      }
    const double o = best == 0 ? 0.0
                               : std::min(static_cast<double>(best) / static_cast<double>(n),
                                          static_cast<double>(best) / static_cast<double>(pred_size[best_p]));
    out.push_back(o);
  }
  return out;
}

}  // namespace facet::testing
