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
  // Single precision: 16-bit counts, and φ to ~1e-7 rad is ~0.1 µm at 20 MHz.
  const auto saturation = static_cast<float>(config.saturation_counts);
  const auto min_amplitude = static_cast<float>(config.min_amplitude);
  const auto to_distance = static_cast<float>(r.ambiguity_m / kTwoPi);
  constexpr auto kTwoPiF = static_cast<float>(kTwoPi);
  for (std::size_t i = 0; i < n; ++i) {
    const float a = m1[i], b = m2[i], c = m3[i], d = m4[i];
    r.intensity[i] = (a + b + c + d) / 4.0f;                              // eq. 1
    const float amplitude = std::sqrt((c - a) * (c - a) + (d - b) * (d - b)) / 2.0f;  // eq. 2
    r.amplitude[i] = amplitude;
    if (!std::isfinite(amplitude)) continue;
    if (std::max(std::max(a, b), std::max(c, d)) >= saturation) {
      ++r.saturated;
      continue;
    }
    if (amplitude < min_amplitude || amplitude == 0.0f) {
      ++r.low_amplitude;
      continue;
    }
    float phi = std::atan2(d - b, a - c);  // eq. 3, quadrant-aware
    if (phi < 0) phi += kTwoPiF;
    if (phi >= kTwoPiF) phi = 0.0f;  // −0 + 2π rounds up to 2π in float
    r.phase_rad[i] = phi;
    r.distance_m[i] = to_distance * phi;  // eq. 4
    ++r.valid;
  }
  r.status = r.valid > 0 ? TofStatus::kOk : TofStatus::kNoValidPixel;
  return r;
}

std::vector<Eigen::Vector3f> UnitPixelRays(const CameraIntrinsics& camera) {
  std::vector<Eigen::Vector3f> rays(std::size_t{camera.width} * camera.height);
  for (std::uint32_t v = 0; v < camera.height; ++v)
    for (std::uint32_t u = 0; u < camera.width; ++u)
      rays[std::size_t{v} * camera.width + u] = camera.BackProjectRange(u, v, 1.0).cast<float>();
  return rays;
}

PointCloud TofToCloud(const std::vector<float>& distance_m, const std::vector<float>& amplitude,
                      const CameraIntrinsics& camera) {
  return TofToCloud(distance_m, amplitude, camera, UnitPixelRays(camera));
}

PointCloud TofToCloud(const std::vector<float>& distance_m, const std::vector<float>& amplitude,
                      const CameraIntrinsics& camera, const std::vector<Eigen::Vector3f>& rays) {
  const std::size_t n = std::size_t{camera.width} * camera.height;
  if (distance_m.size() != n || rays.size() != n || (!amplitude.empty() && amplitude.size() != n))
    throw std::invalid_argument("TofToCloud: " + std::to_string(distance_m.size()) + " distances, " +
                                std::to_string(amplitude.size()) + " amplitudes and " +
                                std::to_string(rays.size()) + " rays for a " + std::to_string(camera.width) +
                                "x" + std::to_string(camera.height) + " camera");
  PointCloud cloud = PointCloud::Organized(camera.width, camera.height);
  cloud.intrinsics = camera;
  cloud.intensity = amplitude.empty() ? std::vector<float>(n, 0.0f) : amplitude;
  // Eq. 6: each point lies at distance D along the unit ray through its pixel.
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(distance_m[i])) cloud.points[i] = rays[i] * distance_m[i];
  return cloud;
}

}  // namespace facet::sensor
