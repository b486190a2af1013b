// Window filters on organized range images: the median of the range and mixed-pixel removal.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "facet/filter/range_filters.hpp"

namespace facet::filter {
namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Median of n <= 9 values by the 19-comparator median-of-9 network (Paeth), branch-free: the
// missing values are padded alternately with +inf and −inf, which keeps the median for odd n and
// gives the upper median for even n.
float MedianOfUpTo9(float* p, std::size_t n) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (std::size_t k = n; k < 9; ++k) p[k] = (k - n) % 2 == 0 ? kInf : -kInf;
  auto sort2 = [p](int a, int b) {
    const float lo = std::min(p[a], p[b]), hi = std::max(p[a], p[b]);
    p[a] = lo;
    p[b] = hi;
  };
  sort2(1, 2), sort2(4, 5), sort2(7, 8), sort2(0, 1), sort2(3, 4), sort2(6, 7), sort2(1, 2), sort2(4, 5);
  sort2(7, 8), sort2(0, 3), sort2(5, 8), sort2(4, 7), sort2(3, 6), sort2(1, 4), sort2(2, 5), sort2(4, 7);
  sort2(4, 2), sort2(6, 4), sort2(4, 2);
  return p[4];
}

float MedianBySorting(float* p, std::size_t n) {
  for (std::size_t a = 1; a < n; ++a)  // insertion sort, n <= 25
    for (std::size_t b = a; b > 0 && p[b - 1] > p[b]; --b) std::swap(p[b - 1], p[b]);
  return p[n / 2];
}

// A window filter on a cloud: `core(range, out)` on its range image, then the points moved to `out`.
template <typename Core>
FilterResult WindowFilter(PointCloud& cloud, const Core& core) {
  if (cloud.empty()) return {FilterStatus::kEmpty, 0, 0};
  if (!cloud.organized()) return {FilterStatus::kNotOrganized, 0, 0};
  const std::vector<float> range = RangeImage(cloud);
  std::vector<float> out;
  const FilterResult result = core(range, out);
  MoveToRanges(cloud, range, out);
  return result;
}

}  // namespace

void Validate(const MedianFilterConfig& c) {
  if (c.window != 3 && c.window != 5)
    throw std::invalid_argument("MedianFilterConfig.window = " + std::to_string(c.window) +
                                " must be 3 or 5");
  if (!(c.max_jump_m > 0) || !std::isfinite(c.max_jump_m))
    throw std::invalid_argument("MedianFilterConfig.max_jump_m = " + std::to_string(c.max_jump_m) +
                                " must be > 0");
  if (c.min_support < 1 || c.min_support > c.window * c.window)
    throw std::invalid_argument("MedianFilterConfig.min_support = " + std::to_string(c.min_support) +
                                " must be in 1..window²");
}

void Validate(const DepthEdgeConfig& c) {
  if (!(c.jump_m > 0) || !std::isfinite(c.jump_m))
    throw std::invalid_argument("DepthEdgeConfig.jump_m = " + std::to_string(c.jump_m) + " must be > 0");
  if (!(c.jump_relative >= 0) || !std::isfinite(c.jump_relative))
    throw std::invalid_argument("DepthEdgeConfig.jump_relative = " + std::to_string(c.jump_relative) +
                                " must be >= 0");
}

FilterResult MedianOfRanges(const std::vector<float>& range, std::uint32_t width, std::uint32_t height,
                            const MedianFilterConfig& config, std::vector<float>& out) {
  FilterResult result;
  out.assign(range.size(), kNaN);
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  const int half = static_cast<int>(config.window / 2);
  const std::size_t need = config.min_support;
  const auto jump = static_cast<float>(config.max_jump_m);
  std::array<float, 25> window{};
  for (int v = 0; v < h; ++v) {
    const bool rows_inside = v >= half && v + half < h;
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float centre = range[i];
      if (std::isnan(centre)) continue;
      std::size_t n = 0;
      if (rows_inside && u >= half && u + half < w) {  // interior: no bounds checks
        for (int dv = -half; dv <= half; ++dv) {
          const float* row = range.data() + static_cast<std::ptrdiff_t>(i) + static_cast<std::ptrdiff_t>(dv) * w;
          for (int du = -half; du <= half; ++du) {
            const float r = row[du];
            window[n] = r;
            n += std::abs(r - centre) <= jump ? 1 : 0;  // false for NaN
          }
        }
      } else {
        for (int vv = std::max(v - half, 0); vv <= std::min(v + half, h - 1); ++vv)
          for (int uu = std::max(u - half, 0); uu <= std::min(u + half, w - 1); ++uu) {
            const float r = range[static_cast<std::size_t>(vv) * w + uu];
            window[n] = r;
            n += std::abs(r - centre) <= jump ? 1 : 0;
          }
      }
      if (n < need) {
        ++result.removed;
        continue;
      }
      const float median = n <= 9 ? MedianOfUpTo9(window.data(), n) : MedianBySorting(window.data(), n);
      out[i] = median;
      result.changed += median != centre ? 1 : 0;
    }
  }
  return result;
}

FilterResult DepthEdgesOfRanges(const std::vector<float>& range, std::uint32_t width, std::uint32_t height,
                                const DepthEdgeConfig& config, std::vector<float>& out) {
  FilterResult result;
  out = range;
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  auto at = [&](int u, int v) {
    return u < 0 || v < 0 || u >= w || v >= h ? kNaN : range[static_cast<std::size_t>(v) * w + u];
  };
  const auto jump = static_cast<float>(config.jump_m), relative = static_cast<float>(config.jump_relative);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float r = range[static_cast<std::size_t>(v) * w + u];
      if (std::isnan(r)) continue;
      const float limit = std::max(jump, relative * r);
      // far: a valid neighbour beyond the limit; near: a valid neighbour within it (NaN is neither).
      auto far = [&](float n) { return std::abs(n - r) > limit; };
      auto near = [&](float n) { return std::abs(n - r) <= limit; };
      const float left = at(u - 1, v), right = at(u + 1, v), up = at(u, v - 1), down = at(u, v + 1);
      const bool between = (far(left) && far(right)) || (far(up) && far(down));
      const bool lone = !near(left) && !near(right) && !near(up) && !near(down) &&
                        (far(left) || far(right) || far(up) || far(down));
      if (between || lone) {
        out[static_cast<std::size_t>(v) * w + u] = kNaN;
        ++result.removed;
      }
    }
  }
  return result;
}

FilterResult FilterMedian(PointCloud& cloud, const MedianFilterConfig& config) {
  Validate(config);
  return WindowFilter(cloud, [&](const std::vector<float>& range, std::vector<float>& out) {
    return MedianOfRanges(range, cloud.width, cloud.height, config, out);
  });
}

FilterResult RemoveDepthEdges(PointCloud& cloud, const DepthEdgeConfig& config) {
  Validate(config);
  return WindowFilter(cloud, [&](const std::vector<float>& range, std::vector<float>& out) {
    return DepthEdgesOfRanges(range, cloud.width, cloud.height, config, out);
  });
}

}  // namespace facet::filter
