// The simulator's four-phase raw frames: m_k = B + A·cos(φ + (k − 1)·π/2), quantised and clipped.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"
#include "facet/sensor/tof.hpp"

namespace facet::sensor {

void Validate(const TofRawConfig& c) {
  RequireConfig("TofRawConfig", c.modulation_frequency_hz > 0 && std::isfinite(c.modulation_frequency_hz),
                "modulation_frequency_hz", c.modulation_frequency_hz, "> 0");
  RequireConfig("TofRawConfig", c.offset_counts >= 0 && std::isfinite(c.offset_counts), "offset_counts",
                c.offset_counts, ">= 0");
  RequireConfig("TofRawConfig", c.amplitude_gain > 0 && std::isfinite(c.amplitude_gain), "amplitude_gain",
                c.amplitude_gain, "> 0");
  RequireConfig("TofRawConfig", c.sample_noise_counts >= 0 && std::isfinite(c.sample_noise_counts),
                "sample_noise_counts", c.sample_noise_counts, ">= 0");
  RequireConfig("TofRawConfig", c.full_scale_counts > 0 && std::isfinite(c.full_scale_counts),
                "full_scale_counts", c.full_scale_counts, "> 0");
}

TofPhaseImages SimulateTofRaw(const PointCloud& image, const TofRawConfig& config, std::uint64_t seed) {
  Validate(config);
  if (!image.organized() || image.intensity.size() != image.size())
    throw std::invalid_argument("SimulateTofRaw: needs an organized range image with an amplitude image");
  const double ambiguity = 0.5 * ModulationWavelength(config.modulation_frequency_hz);
  TofPhaseImages raw;
  raw.width = image.width;
  raw.height = image.height;
  raw.modulation_frequency_hz = config.modulation_frequency_hz;
  for (auto& m : raw.m) m.resize(image.size());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < image.size(); ++i) {
    double amplitude = 0.0, phi = 0.0;
    if (image.IsValid(i)) {
      const double d = image.points[i].cast<double>().norm();
      const double cycles = d / ambiguity;
      phi = 2.0 * std::numbers::pi * (cycles - std::floor(cycles));  // eq. 4 inverted, wrapped
      amplitude = config.amplitude_gain * std::max(0.0f, image.intensity[i]);
    }
    for (int k = 0; k < 4; ++k) {
      double m = config.offset_counts + amplitude + amplitude * std::cos(phi + k * 0.5 * std::numbers::pi);
      if (config.sample_noise_counts > 0) m += config.sample_noise_counts * noise(rng);
      raw.m[k][i] = static_cast<float>(std::clamp(std::round(m), 0.0, config.full_scale_counts));
    }
  }
  return raw;
}

}  // namespace facet::sensor
