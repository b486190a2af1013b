#include "facet/io/label_image.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "facet/core/plane_accumulator.hpp"
#include "facet/io/atomic_file.hpp"

namespace facet::io {

std::array<std::uint8_t, 3> LabelColour(std::uint32_t label, bool valid) {
  if (!valid) return {0, 0, 0};
  if (label == 0) return {90, 90, 90};
  // Golden-angle hues, saturation and value alternating a little so that many ids stay apart.
  const double hue = std::fmod(static_cast<double>(label) * 137.508, 360.0) / 60.0;
  const double s = label % 2 ? 0.85 : 0.65, v = label % 3 ? 0.95 : 0.8;
  const double c = v * s, x = c * (1.0 - std::abs(std::fmod(hue, 2.0) - 1.0)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  auto byte = [](double t) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(t, 0.0, 1.0))); };
  return {byte(r + m), byte(g + m), byte(b + m)};
}

namespace {

void Put(RgbImage& image, std::size_t pixel, const std::array<std::uint8_t, 3>& c) {
  image.rgb[3 * pixel] = c[0];
  image.rgb[3 * pixel + 1] = c[1];
  image.rgb[3 * pixel + 2] = c[2];
}

RgbImage Panorama(const PointCloud& cloud, const std::vector<std::uint32_t>& labels, const LabelImageConfig& config) {
  RgbImage image;
  image.width = config.panorama_width;
  image.height = config.panorama_height;
  image.rgb.assign(3 * static_cast<std::size_t>(image.width) * image.height, 0);
  // Axes: "up" along the direction of least spread of the cloud, azimuth zero along the largest.
  PlaneAccumulator all;
  bool first = true;
  for (const auto& p : cloud.points)
    if (p.allFinite()) {
      if (first) all = PlaneAccumulator(p.cast<double>());
      first = false;
      all.Add(p.cast<double>());
    }
  if (all.count() == 0) return image;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(all.Covariance());
  const Eigen::Vector3d up = es.eigenvectors().col(0), ahead = es.eigenvectors().col(2), left = up.cross(ahead);
  const Eigen::Vector3d origin = cloud.sensor_pose.translation;
  const double lo = config.min_elevation_deg * std::numbers::pi / 180.0;
  const double hi = config.max_elevation_deg * std::numbers::pi / 180.0;
  std::vector<float> depth(static_cast<std::size_t>(image.width) * image.height, std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d q = cloud.points[i].cast<double>() - origin;
    if (!q.allFinite()) continue;
    const double range = q.norm();
    if (!(range > 0.0)) continue;
    const double azimuth = std::atan2(q.dot(left), q.dot(ahead));
    const double elevation = std::asin(std::clamp(q.dot(up) / range, -1.0, 1.0));
    if (elevation < lo || elevation > hi) continue;
    const auto u = static_cast<std::uint32_t>(
        std::min<double>(image.width - 1, (std::numbers::pi - azimuth) / (2 * std::numbers::pi) * image.width));
    const auto v = static_cast<std::uint32_t>(std::min<double>(image.height - 1, (hi - elevation) / (hi - lo) * image.height));
    const std::size_t pixel = static_cast<std::size_t>(v) * image.width + u;
    if (static_cast<float>(range) >= depth[pixel]) continue;
    depth[pixel] = static_cast<float>(range);
    Put(image, pixel, LabelColour(labels[i], true));
  }
  return image;
}

}  // namespace

RgbImage RenderLabels(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                      const LabelImageConfig& config) {
  if (labels.size() != cloud.size())
    throw std::invalid_argument("RenderLabels: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(cloud.size()) + " points");
  if (config.panorama_width < 8 || config.panorama_height < 8 || config.panorama_width > 16384 ||
      config.panorama_height > 16384)
    throw std::invalid_argument("LabelImageConfig: panorama size must be in 8..16384");
  if (!(config.min_elevation_deg >= -90.0 && config.min_elevation_deg < config.max_elevation_deg &&
        config.max_elevation_deg <= 90.0))
    throw std::invalid_argument("LabelImageConfig: elevations must satisfy -90 <= min < max <= 90");
  if (!cloud.organized()) return Panorama(cloud, labels, config);
  RgbImage image;
  image.width = cloud.width;
  image.height = cloud.height;
  image.rgb.resize(3 * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) Put(image, i, LabelColour(labels[i], cloud.IsValid(i)));
  return image;
}

RgbImage RenderMeshLabels(const TriangleMesh& mesh, const CameraIntrinsics& camera) {
  mesh.CheckConsistent();
  if (camera.width == 0 || camera.height == 0 || camera.width > 16384 || camera.height > 16384 ||
      !(camera.fx > 0.0) || !(camera.fy > 0.0))
    throw std::invalid_argument("RenderMeshLabels: intrinsics need a size in 1..16384 and fx, fy > 0");
  RgbImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.rgb.assign(3 * static_cast<std::size_t>(image.width) * image.height, 0);
  std::vector<double> inv_depth(static_cast<std::size_t>(image.width) * image.height, 0.0);  // 1/z, 0 = empty
  const auto& v = mesh.vertices.points;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Eigen::Vector3d s[3];  // u, v, 1/z
    bool behind = false;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = v[mesh.triangles[t][static_cast<std::size_t>(k)]].cast<double>();
      if (!(p.z() > 0.0)) behind = true;
      s[k] = {camera.fx * p.x() / p.z() + camera.cx, camera.fy * p.y() / p.z() + camera.cy, 1.0 / p.z()};
    }
    if (behind) continue;
    const double area = (s[1].x() - s[0].x()) * (s[2].y() - s[0].y()) - (s[2].x() - s[0].x()) * (s[1].y() - s[0].y());
    if (!(std::abs(area) > 1e-12)) continue;
    const double lo_u = std::max(0.0, std::floor(std::min({s[0].x(), s[1].x(), s[2].x()})));
    const double hi_u = std::min(image.width - 1.0, std::ceil(std::max({s[0].x(), s[1].x(), s[2].x()})));
    const double lo_v = std::max(0.0, std::floor(std::min({s[0].y(), s[1].y(), s[2].y()})));
    const double hi_v = std::min(image.height - 1.0, std::ceil(std::max({s[0].y(), s[1].y(), s[2].y()})));
    const auto colour = LabelColour(mesh.triangle_labels.empty() ? 1u : mesh.triangle_labels[t], true);
    for (double pv = lo_v; pv <= hi_v; ++pv)
      for (double pu = lo_u; pu <= hi_u; ++pu) {
        // Barycentric weights of the pixel centre; 1/z is linear in screen space.
        double w[3];
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d& a = s[(k + 1) % 3];
          const Eigen::Vector3d& b = s[(k + 2) % 3];
          w[k] = ((b.x() - a.x()) * (pv - a.y()) - (pu - a.x()) * (b.y() - a.y())) / area;
        }
        if (w[0] < 0.0 || w[1] < 0.0 || w[2] < 0.0) continue;
        const double iz = w[0] * s[0].z() + w[1] * s[1].z() + w[2] * s[2].z();
        const std::size_t pixel = static_cast<std::size_t>(pv) * image.width + static_cast<std::size_t>(pu);
        if (iz <= inv_depth[pixel]) continue;
        inv_depth[pixel] = iz;
        Put(image, pixel, colour);
      }
  }
  return image;
}

void WriteLabelImage(const std::filesystem::path& path, const PointCloud& cloud,
                     const std::vector<std::uint32_t>& labels, const LabelImageConfig& config) {
  WriteFileAtomically(path, EncodePngRgb(RenderLabels(cloud, labels, config)));
}

}  // namespace facet::io
