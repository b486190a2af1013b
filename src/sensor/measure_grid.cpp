#include "measure_grid.hpp"

#include <cmath>
#include <limits>

namespace facet::sensor::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ideal (noise-free) return of one ray, compact: frames of 10^6 rays and more are common.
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
    const Eigen::Vector3d& d = spec.directions[i];
    if (spec.along_z && !(d.z() > 0.0)) continue;
    const Hit hit = caster.Cast(origin, R * d);
    if (!hit.hit) continue;
    ideal[i].range_m = hit.range_m;
    ideal[i].normal_sensor = (R.transpose() * hit.normal).cast<float>();
    ideal[i].labels = hit.labels;
  }
  return ideal;
}

}  // namespace

GridResult MeasureGrid(const RayCaster& caster, const GridSpec& spec, const NoiseConfig& noise,
                       const Pose3& T_world_sensor, std::mt19937_64& rng) {
  const std::vector<IdealRay> ideal = CastAll(caster, spec, T_world_sensor);
  const std::size_t n = spec.directions.size();
  // The ideal measured value: range along the ray, or depth z.
  auto ideal_value = [&](std::size_t i) {
    return spec.along_z ? ideal[i].range_m * spec.directions[i].z() : ideal[i].range_m;
  };
  std::vector<double> value(n);
  std::vector<Labels> labels(n);
  for (std::size_t i = 0; i < n; ++i) {
    value[i] = ideal_value(i);
    if (ideal[i].hit()) labels[i] = ideal[i].labels;
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  // Mixed pixels: the footprint straddles a depth discontinuity towards a 4-neighbour, i.e. the
  // neighbour's surface point lies off this pixel's tangent plane by more than depth_edge_m.
  if (noise.mixed_pixel_probability > 0.0) {
    const auto w = static_cast<std::int64_t>(spec.width), h = static_cast<std::int64_t>(spec.height);
    for (std::int64_t v = 0; v < h; ++v) {
      for (std::int64_t u = 0; u < w; ++u) {
        const auto i = static_cast<std::size_t>(v * w + u);
        if (!ideal[i].hit()) continue;
        const Eigen::Vector3d p_i = ideal[i].range_m * spec.directions[i];
        const Eigen::Vector3d n_i = ideal[i].normal_sensor.cast<double>();
        std::size_t candidates[4];
        int count = 0;
        const std::int64_t du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
        for (int k = 0; k < 4; ++k) {
          const std::int64_t nu = u + du[k], nv = v + dv[k];
          if (nu < 0 || nv < 0 || nu >= w || nv >= h) continue;
          const auto j = static_cast<std::size_t>(nv * w + nu);
          if (!ideal[j].hit()) continue;
          const double off = n_i.dot(ideal[j].range_m * spec.directions[j] - p_i);
          if (std::abs(off) > noise.depth_edge_m) candidates[count++] = j;
        }
        if (count == 0 || unit(rng) >= noise.mixed_pixel_probability) continue;
        const std::size_t j = candidates[std::min<std::size_t>(static_cast<std::size_t>(unit(rng) * count),
                                                               static_cast<std::size_t>(count - 1))];
        const double weight = unit(rng);
        value[i] = weight * ideal_value(i) + (1.0 - weight) * ideal_value(j);
        labels[i] = Labels{};
      }
    }
  }

  GridResult result;
  result.range_m.assign(n, kNaN);
  result.labels.assign(n, Labels{});
  if (spec.amplitude) result.amplitude.assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    double m = value[i];
    bool outlier = false;
    if (std::isfinite(m)) {
      const double sigma = NoiseSigma(noise, ideal_value(i));
      if (sigma > 0.0) m += sigma * gauss(rng);
    }
    if (noise.outlier_fraction > 0.0 && unit(rng) < noise.outlier_fraction) {
      m = spec.min_value_m + (spec.max_value_m - spec.min_value_m) * unit(rng);
      outlier = true;
    }
    if (!(m >= spec.min_value_m && m <= spec.max_value_m)) continue;
    const Eigen::Vector3d& d = spec.directions[i];
    const double range = spec.along_z ? m / d.z() : m;
    result.range_m[i] = range;
    result.labels[i] = outlier ? Labels{} : labels[i];
    if (!spec.amplitude) continue;
    double a = 0.0;
    if (outlier || !ideal[i].hit()) {
      a = noise.amplitude_at_1m / (range * range) * unit(rng);
    } else {
      const double cos_incidence = std::abs(ideal[i].normal_sensor.cast<double>().dot(d));
      a = noise.amplitude_at_1m * cos_incidence / (range * range);
      if (noise.amplitude_noise > 0.0) a += noise.amplitude_noise * gauss(rng);
    }
    result.amplitude[i] = static_cast<float>(std::max(0.0, a));
  }
  return result;
}

void FillCloud(const GridSpec& spec, const GridResult& result, PointCloud& cloud) {
  const std::size_t n = spec.directions.size();
  cloud.AddExtra("plane_id", FieldType::kUInt32);
  cloud.AddExtra("object_id", FieldType::kUInt32);
  cloud.AddExtra("class", FieldType::kUInt32);
  // References taken after every AddExtra: adding a field may move the others.
  ExtraField& plane = *cloud.FindExtra("plane_id");
  ExtraField& object = *cloud.FindExtra("object_id");
  ExtraField& cls = *cloud.FindExtra("class");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(result.range_m[i])) {
      cloud.points[i] = Eigen::Vector3f::Constant(nan);
      continue;
    }
    cloud.points[i] = (spec.directions[i] * result.range_m[i]).cast<float>();
    const Labels& l = result.labels[i];
    plane.values[i] = l.plane_id;
    object.values[i] = l.object_id;
    cls.values[i] = static_cast<double>(l.surface_class);
  }
  if (spec.amplitude) cloud.intensity = result.amplitude;
}

}  // namespace facet::sensor::detail
