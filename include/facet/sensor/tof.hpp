#pragma once
/// \file Time-of-flight phase decoding (seed 004 eq. 1–4), two-frequency unwrapping, and the
/// simulator's four-phase raw frames.
///
/// A continuous-wave ToF pixel samples the correlation of the returned light four times, a quarter
/// period apart: m_k = B + A·cos(φ + (k − 1)·π/2), k = 1..4. Then (seed 004)
///   I = (m1 + m2 + m3 + m4) / 4                    (eq. 1, intensity)
///   A = √((m3 − m1)² + (m4 − m2)²) / 2              (eq. 2, amplitude)
///   φ = atan2(m4 − m2, m1 − m3) ∈ [0, 2π)           (eq. 3, the quadrant-aware arctan)
///   D = λ/2 · φ/2π,   λ = c / f_mod                 (eq. 4, radial distance)
/// so every distance is known modulo the ambiguity interval λ/2 (7.49 m at 20 MHz).
#include <array>
#include <cstdint>
#include <vector>

#include "facet/core/intrinsics.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::sensor {

inline constexpr double kSpeedOfLight_m_per_s = 299'792'458.0;

/// Four phase images m1..m4 of one modulation frequency, row-major, width·height each [counts].
struct TofPhaseImages {
  std::uint32_t width = 0, height = 0;
  std::array<std::vector<float>, 4> m;
  double modulation_frequency_hz = 20e6;  ///< [Hz], > 0
};

struct TofDecodeConfig {
  double saturation_counts = 65535.0;  ///< [counts], > 0: a sample >= this marks the pixel saturated
  double min_amplitude = 1.0;          ///< [counts], >= 0: below it the phase is noise (pixel invalid)
};
/// Throws std::invalid_argument naming the field and value.
void Validate(const TofDecodeConfig& config);

enum class TofStatus : std::uint8_t {
  kOk,
  kSizeMismatch,  ///< the four images differ in size from width·height (nothing decoded)
  kEmpty,         ///< zero pixels
  kNoValidPixel,  ///< decoded, but every pixel is saturated, non-finite or below min_amplitude
};
const char* ToString(TofStatus status);

/// Per-pixel images of one frame; distance_m is NaN where the pixel is invalid.
struct TofDecodeResult {
  TofStatus status = TofStatus::kEmpty;
  std::uint32_t width = 0, height = 0;
  std::vector<float> intensity;   ///< I [counts], eq. 1
  std::vector<float> amplitude;   ///< A [counts], eq. 2
  std::vector<float> phase_rad;   ///< φ [rad] in [0, 2π), eq. 3; NaN where invalid
  std::vector<float> distance_m;  ///< D [m], eq. 4; NaN where invalid
  double wavelength_m = 0.0;      ///< λ = c / f
  double ambiguity_m = 0.0;       ///< λ / 2: distances are known modulo this
  std::size_t saturated = 0;      ///< pixels with a sample at or above saturation
  std::size_t low_amplitude = 0;  ///< pixels below min_amplitude (zero amplitude included)
  std::size_t valid = 0;
};

/// Wavelength λ = c / f [m]; std::invalid_argument unless f > 0 and finite.
double ModulationWavelength(double modulation_frequency_hz);

/// Eq. 1–4 for every pixel. Never throws for data: mismatched sizes give kSizeMismatch.
TofDecodeResult DecodeTof(const TofPhaseImages& raw, const TofDecodeConfig& config = {});

/// Two decodes of the same scene at different modulation frequencies give the distance modulo
/// both ambiguity intervals; the pair of wrap counts (n1, n2) with the closest agreement within
/// max_range_m is chosen and the amplitude-weighted mean of both unwrapped distances returned.
struct TofUnwrapConfig {
  double max_range_m = 30.0;        ///< [m], > 0: the farthest distance considered
  double max_disagreement_m = 0.1;  ///< [m], > 0: above it the pixel is invalid (no consistent pair)
};
void Validate(const TofUnwrapConfig& config);

struct TofUnwrapResult {
  TofStatus status = TofStatus::kEmpty;
  std::vector<float> distance_m;     ///< NaN where either frame is invalid or no pair agrees
  double unambiguous_range_m = 0.0;  ///< c / (2·gcd(f1, f2)) where the gcd is found, else max_range_m
  std::size_t valid = 0;
  std::size_t inconsistent = 0;  ///< both frames valid but no wrap pair within max_disagreement_m
};
TofUnwrapResult UnwrapTwoFrequencies(const TofDecodeResult& first, const TofDecodeResult& second,
                                     const TofUnwrapConfig& config = {});

/// Back-projection (seed 004 eq. 5–6): the organized cloud of radial distances `distance_m`
/// (width·height of `camera`) along the camera's pixel rays; `amplitude` (may be empty) becomes
/// cloud.intensity. std::invalid_argument when the sizes disagree.
PointCloud TofToCloud(const std::vector<float>& distance_m, const std::vector<float>& amplitude,
                      const CameraIntrinsics& camera);
/// The unit ray of every pixel of `camera` (row-major, distortion undone): what TofToCloud
/// scales by the distances. A stream of frames of one camera computes them once.
std::vector<Eigen::Vector3f> UnitPixelRays(const CameraIntrinsics& camera);
/// TofToCloud with the rays given (UnitPixelRays(camera)); std::invalid_argument on sizes.
PointCloud TofToCloud(const std::vector<float>& distance_m, const std::vector<float>& amplitude,
                      const CameraIntrinsics& camera, const std::vector<Eigen::Vector3f>& rays);

/// The simulator's raw frame: four phase samples per pixel of a simulated ToF range image
/// (SimulateRangeCamera with amplitude), quantised to 16-bit counts.
struct TofRawConfig {
  double modulation_frequency_hz = 20e6;  ///< [Hz], > 0 (CamCube 2.0 and SR-3000 default)
  double offset_counts = 2000.0;          ///< [counts], >= 0: background light and bias
  double amplitude_gain = 0.25;           ///< [counts per amplitude unit], > 0: A = gain · amplitude
  double sample_noise_counts = 0.0;       ///< [counts], >= 0: σ of Gaussian noise on each m_k
  double full_scale_counts = 65535.0;     ///< [counts], > 0: samples clip here (saturation)
};
void Validate(const TofRawConfig& config);

/// m_k = B + A·cos(φ + (k − 1)·π/2) with B = offset_counts + A (the returned light raises the
/// mean level, so samples are never negative) and φ = 2π·(2D/λ mod 1) from each pixel's radial
/// distance (distance beyond λ/2 wraps, as on the real sensor); invalid pixels get A = 0.
/// Samples are rounded and clipped to [0, full_scale_counts]: near bright surfaces saturate.
/// std::invalid_argument when the cloud is not organized or lacks the amplitude image.
TofPhaseImages SimulateTofRaw(const PointCloud& range_image, const TofRawConfig& config, std::uint64_t seed);

}  // namespace facet::sensor
