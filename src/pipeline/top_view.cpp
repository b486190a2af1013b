#include "top_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace facet::pipeline::detail {
namespace {

// The q-quantile of `values` (0 <= q <= 1); values is reordered.
double Quantile(std::vector<double>& values, double q) {
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

}  // namespace

io::RgbImage RenderTopView(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                           const Eigen::Vector3d& up, const TopViewConfig& config) {
  const Eigen::Vector3d u = up.normalized();
  // Two axes across the up direction: the image's x and y.
  const Eigen::Vector3d ax = (std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(u).normalized();
  const Eigen::Vector3d ay = u.cross(ax);
  std::vector<double> xs, ys, hs;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    xs.push_back(p.dot(ax));
    ys.push_back(p.dot(ay));
    hs.push_back(p.dot(u));
  }
  io::RgbImage image;
  if (xs.empty()) return image;
  // Robust bounds: stray points (outliers, mixed pixels) do not shrink the picture.
  const double x0 = Quantile(xs, 0.005), x1 = Quantile(xs, 0.995);
  const double y0 = Quantile(ys, 0.005), y1 = Quantile(ys, 0.995);
  const double h0 = Quantile(hs, 0.005), h1 = Quantile(hs, 0.995);
  const double cut = h0 + config.cut_fraction * (h1 - h0);
  const double side = std::max({x1 - x0, y1 - y0, 1e-6});
  const double pixel = std::max(side / std::max<std::uint32_t>(config.max_side_px, 16), config.min_pixel_m);
  image.width = static_cast<std::uint32_t>((x1 - x0) / pixel) + 1;
  image.height = static_cast<std::uint32_t>((y1 - y0) / pixel) + 1;
  image.rgb.assign(std::size_t{3} * image.width * image.height, 0);
  std::vector<double> top(std::size_t{image.width} * image.height, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.IsValid(i)) continue;
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    const double x = p.dot(ax), y = p.dot(ay), h = p.dot(u);
    if (x < x0 || x > x1 || y < y0 || y > y1 || h > cut) continue;
    const auto px = std::min(static_cast<std::uint32_t>((x - x0) / pixel), image.width - 1);
    const auto py = std::min(static_cast<std::uint32_t>((y1 - y) / pixel), image.height - 1);  // rows downwards
    const std::size_t k = std::size_t{py} * image.width + px;
    if (h <= top[k]) continue;
    top[k] = h;
    const auto c = io::LabelColour(i < labels.size() ? labels[i] : 0, true);
    std::copy(c.begin(), c.end(), image.rgb.begin() + static_cast<std::ptrdiff_t>(3 * k));
  }
  // Coarse pixels (min_pixel_m) are shown as blocks, so that the picture is not a thumbnail.
  const std::uint32_t factor = std::max<std::uint32_t>(1, config.min_side_px / std::max(image.width, image.height));
  if (factor == 1) return image;
  io::RgbImage big;
  big.width = image.width * factor;
  big.height = image.height * factor;
  big.rgb.resize(std::size_t{3} * big.width * big.height);
  for (std::uint32_t v = 0; v < big.height; ++v)
    for (std::uint32_t x = 0; x < big.width; ++x)
      for (int c = 0; c < 3; ++c)
        big.rgb[3 * (std::size_t{v} * big.width + x) + c] =
            image.rgb[3 * (std::size_t{v / factor} * image.width + x / factor) + c];
  return big;
}

}  // namespace facet::pipeline::detail
