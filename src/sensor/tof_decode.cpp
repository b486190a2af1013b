// Seed 004 eq. 1–4: intensity, amplitude, phase and distance from four phase samples.
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "facet/sensor/tof.hpp"

namespace facet::sensor {
namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

const char* ToString(TofStatus status) {
  switch (status) {
    case TofStatus::kOk:
      return "ok";
    case TofStatus::kSizeMismatch:
      return "size_mismatch";
    case TofStatus::kEmpty:
      return "empty";
    case TofStatus::kNoValidPixel:
      return "no_valid_pixel";
  }
  return "unknown";
}

void Validate(const TofDecodeConfig& c) {
  if (!(c.saturation_counts > 0) || !std::isfinite(c.saturation_counts))
    throw std::invalid_argument("TofDecodeConfig.saturation_counts = " + std::to_string(c.saturation_counts) +
                                " must be > 0");
  if (!(c.min_amplitude >= 0) || !std::isfinite(c.min_amplitude))
    throw std::invalid_argument("TofDecodeConfig.min_amplitude = " + std::to_string(c.min_amplitude) +
                                " must be >= 0");
}

double ModulationWavelength(double f) {
  if (!(f > 0) || !std::isfinite(f))
    throw std::invalid_argument("modulation frequency = " + std::to_string(f) + " Hz must be > 0");
  return kSpeedOfLight_m_per_s / f;
}

TofDecodeResult DecodeTof(const TofPhaseImages& raw, const TofDecodeConfig& config) {
  Validate(config);
  TofDecodeResult r;
  r.wavelength_m = ModulationWavelength(raw.modulation_frequency_hz);
  r.ambiguity_m = 0.5 * r.wavelength_m;
  r.width = raw.width;
  r.height = raw.height;
  const std::size_t n = std::size_t{raw.width} * raw.height;
  for (const auto& image : raw.m)
    if (image.size() != n) {
      r.status = TofStatus::kSizeMismatch;
      return r;
    }
  if (n == 0) return r;  // kEmpty
  r.intensity.resize(n);
  r.amplitude.resize(n);
  r.phase_rad.assign(n, kNaN);
  r.distance_m.assign(n, kNaN);
  const auto& [m1, m2, m3, m4] = raw.m;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = m1[i], b = m2[i], c = m3[i], d = m4[i];
    r.intensity[i] = static_cast<float>((a + b + c + d) / 4.0);                       // eq. 1
    const double amplitude = std::sqrt((c - a) * (c - a) + (d - b) * (d - b)) / 2.0;  // eq. 2
    r.amplitude[i] = static_cast<float>(amplitude);
    if (!std::isfinite(amplitude)) continue;
    if (std::max(std::max(a, b), std::max(c, d)) >= config.saturation_counts) {
      ++r.saturated;
      continue;
    }
    if (amplitude < config.min_amplitude || amplitude == 0.0) {
      ++r.low_amplitude;
      continue;
    }
    double phi = std::atan2(d - b, a - c);  // eq. 3, quadrant-aware
    if (phi < 0) phi += kTwoPi;
    r.phase_rad[i] = static_cast<float>(phi);
    r.distance_m[i] = static_cast<float>(r.ambiguity_m * phi / kTwoPi);  // eq. 4
    ++r.valid;
  }
  r.status = r.valid > 0 ? TofStatus::kOk : TofStatus::kNoValidPixel;
  return r;
}

PointCloud TofToCloud(const std::vector<float>& distance_m, const std::vector<float>& amplitude,
                      const CameraIntrinsics& camera) {
  const std::size_t n = std::size_t{camera.width} * camera.height;
  if (distance_m.size() != n || (!amplitude.empty() && amplitude.size() != n))
    throw std::invalid_argument("TofToCloud: " + std::to_string(distance_m.size()) + " distances and " +
                                std::to_string(amplitude.size()) + " amplitudes for a " +
                                std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                                " camera");
  PointCloud cloud = PointCloud::Organized(camera.width, camera.height);
  cloud.intrinsics = camera;
  cloud.intensity = amplitude.empty() ? std::vector<float>(n, 0.0f) : amplitude;
  for (std::uint32_t v = 0; v < camera.height; ++v)
    for (std::uint32_t u = 0; u < camera.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      if (!std::isfinite(distance_m[i])) continue;
      // Eq. 6: the point lies at distance D along the unit ray through the pixel.
      cloud.points[i] = camera.BackProjectRange(u, v, distance_m[i]).cast<float>();
    }
  return cloud;
}

}  // namespace facet::sensor
