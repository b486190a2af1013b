#include "measure_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace facet::sensor::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ideal (noise-free) return of one ray, kept compact.
struct IdealRay {
  double range_m = kNaN;                                    // NaN = no hit
  Eigen::Vector3f normal_sensor = Eigen::Vector3f::Zero();  // unit, sensor frame
  Labels labels;
  bool hit() const { return !std::isnan(range_m); }
};

std::vector<IdealRay> CastAll(const RayCaster& caster, const GridSpec& spec, const Pose3& T_world_sensor) {
  const std::size_t n = spec.directions.size();
  std::vector<IdealRay> ideal(n);
  const Eigen::Matrix3d R = T_world_sensor.rotation.toRotationMatrix();
  const Eigen::Vector3d& origin = T_world_sensor.translation;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = spec.directions[i].cast<double>();
    if (spec.along_z && !(d.z() > 0.0)) continue;
    const Hit hit = caster.Cast(origin, R * d);
    if (!hit.hit) continue;
    ideal[i].range_m = hit.range_m;
    ideal[i].normal_sensor = (R.transpose() * hit.normal).cast<float>();
    ideal[i].labels = hit.labels;
  }
  return ideal;
}

// Mixed pixels: the footprint straddles a depth discontinuity towards a 4-neighbour, i.e. the
// neighbour's surface point lies off this pixel's tangent plane by more than depth_edge_m.
// Returns (pixel, mixed value) pairs in pixel order.
std::vector<std::pair<std::size_t, double>> MixPixels(const GridSpec& spec,
                                                      const std::vector<IdealRay>& ideal,
                                                      const NoiseConfig& noise, std::mt19937_64& rng) {
  std::vector<std::pair<std::size_t, double>> mixed;
  if (!(noise.mixed_pixel_probability > 0.0)) return mixed;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto value = [&](std::size_t i) {
    return spec.along_z ? ideal[i].range_m * spec.directions[i].z() : ideal[i].range_m;
  };
  const auto w = static_cast<std::int64_t>(spec.width), h = static_cast<std::int64_t>(spec.height);
  const std::int64_t du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
  for (std::int64_t v = 0; v < h; ++v) {
    for (std::int64_t u = 0; u < w; ++u) {
      const auto i = static_cast<std::size_t>(v * w + u);
      if (!ideal[i].hit()) continue;
      const Eigen::Vector3d p_i = ideal[i].range_m * spec.directions[i].cast<double>();
      const Eigen::Vector3d n_i = ideal[i].normal_sensor.cast<double>();
      std::size_t candidates[4];
      std::size_t count = 0;
      for (int k = 0; k < 4; ++k) {
        const std::int64_t nu = u + du[k], nv = v + dv[k];
        if (nu < 0 || nv < 0 || nu >= w || nv >= h) continue;
        const auto j = static_cast<std::size_t>(nv * w + nu);
        if (!ideal[j].hit()) continue;
        const double off = n_i.dot(ideal[j].range_m * spec.directions[j].cast<double>() - p_i);
        if (std::abs(off) > noise.depth_edge_m) candidates[count++] = j;
      }
      if (count == 0 || unit(rng) >= noise.mixed_pixel_probability) continue;
      const std::size_t j =
          candidates[std::min(static_cast<std::size_t>(unit(rng) * static_cast<double>(count)), count - 1)];
      const double weight = unit(rng);
      mixed.emplace_back(i, weight * value(i) + (1.0 - weight) * value(j));
    }
  }
  return mixed;
}

}  // namespace

PointCloud MeasureGrid(const RayCaster& caster, const GridSpec& spec, const NoiseConfig& noise,
                       const Pose3& T_world_sensor, std::mt19937_64& rng) {
  const std::vector<IdealRay> ideal = CastAll(caster, spec, T_world_sensor);
  const auto mixed = MixPixels(spec, ideal, noise, rng);
  const std::size_t n = spec.directions.size();
  PointCloud cloud = PointCloud::Organized(spec.width, spec.height);
  cloud.AddExtra("plane_id", FieldType::kUInt32);
  cloud.AddExtra("object_id", FieldType::kUInt32);
  cloud.AddExtra("class", FieldType::kUInt32);
  // References taken after every AddExtra: adding a field may move the others.
  std::vector<double>& plane = cloud.FindExtra("plane_id")->values;
  std::vector<double>& object = cloud.FindExtra("object_id")->values;
  std::vector<double>& cls = cloud.FindExtra("class")->values;
  if (spec.amplitude) cloud.intensity.assign(n, 0.0f);
  if (spec.true_normals) cloud.normals.assign(n, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));

  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto next_mixed = mixed.begin();
  for (std::size_t i = 0; i < n; ++i) {
    const double d_z = spec.directions[i].z();
    const double ideal_value = spec.along_z ? ideal[i].range_m * d_z : ideal[i].range_m;
    double m = ideal_value;
    bool surface = ideal[i].hit();  // false for mixed pixels and outliers: no ground truth
    if (next_mixed != mixed.end() && next_mixed->first == i) {
      m = (next_mixed++)->second;
      surface = false;
    }
    if (std::isfinite(m)) {
      const double sigma = NoiseSigma(noise, ideal_value);
      if (sigma > 0.0) m += sigma * gauss(rng);
    }
    bool outlier = false;
    if (noise.outlier_fraction > 0.0 && unit(rng) < noise.outlier_fraction) {
      m = spec.min_value_m + (spec.max_value_m - spec.min_value_m) * unit(rng);
      outlier = true;
      surface = false;
    }
    if (!(m >= spec.min_value_m && m <= spec.max_value_m)) continue;  // stays NaN, labels 0
    const double range = spec.along_z ? m / d_z : m;
    const Eigen::Vector3d d = spec.directions[i].cast<double>();
    cloud.points[i] = (d * range).cast<float>();
    if (surface) {
      plane[i] = ideal[i].labels.plane_id;
      object[i] = ideal[i].labels.object_id;
      cls[i] = static_cast<double>(ideal[i].labels.surface_class);
      if (spec.true_normals) cloud.normals[i] = ideal[i].normal_sensor;
    }
    if (!spec.amplitude) continue;
    double a = 0.0;
    if (outlier || !ideal[i].hit()) {
      a = noise.amplitude_at_1m / (range * range) * unit(rng);
    } else {  // mixed pixels keep the amplitude of their own surface
      const double cos_incidence = std::abs(ideal[i].normal_sensor.cast<double>().dot(d));
      a = noise.amplitude_at_1m * cos_incidence / (range * range);
      if (noise.amplitude_noise > 0.0) a += noise.amplitude_noise * gauss(rng);
    }
    cloud.intensity[i] = static_cast<float>(std::max(0.0, a));
  }
  return cloud;
}

}  // namespace facet::sensor::detail
