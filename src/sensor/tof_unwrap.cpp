// Two-frequency phase unwrapping: the wrap counts whose distances agree best.
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "facet/sensor/tof.hpp"

namespace facet::sensor {

void Validate(const TofUnwrapConfig& c) {
  if (!(c.max_range_m > 0) || !std::isfinite(c.max_range_m) || c.max_range_m > 1e5)
    throw std::invalid_argument("TofUnwrapConfig.max_range_m = " + std::to_string(c.max_range_m) +
                                " must be in (0, 1e5]");
  if (!(c.max_disagreement_m > 0) || !std::isfinite(c.max_disagreement_m))
    throw std::invalid_argument(
        "TofUnwrapConfig.max_disagreement_m = " + std::to_string(c.max_disagreement_m) + " must be > 0");
}

TofUnwrapResult UnwrapTwoFrequencies(const TofDecodeResult& first, const TofDecodeResult& second,
                                     const TofUnwrapConfig& config) {
  Validate(config);
  TofUnwrapResult r;
  const std::size_t n = first.distance_m.size();
  if (first.width != second.width || first.height != second.height || second.distance_m.size() != n ||
      first.amplitude.size() != n || second.amplitude.size() != n) {
    r.status = TofStatus::kSizeMismatch;
    return r;
  }
  if (n == 0) return r;
  const double a1 = first.ambiguity_m, a2 = second.ambiguity_m;
  if (!(a1 > 0) || !(a2 > 0) || std::abs(a1 - a2) < 1e-9) {
    r.status = TofStatus::kNoValidPixel;  // equal frequencies carry no extra information
    r.distance_m.assign(n, std::numeric_limits<float>::quiet_NaN());
    return r;
  }
  const auto f1 = static_cast<std::uint64_t>(std::llround(kSpeedOfLight_m_per_s / (2 * a1)));
  const auto f2 = static_cast<std::uint64_t>(std::llround(kSpeedOfLight_m_per_s / (2 * a2)));
  const std::uint64_t g = std::gcd(f1, f2);
  r.unambiguous_range_m = g > 0 ? kSpeedOfLight_m_per_s / (2.0 * static_cast<double>(g)) : config.max_range_m;
  const int max_wraps = static_cast<int>(std::floor(config.max_range_m / a1));
  r.distance_m.assign(n, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < n; ++i) {
    const double d1 = first.distance_m[i], d2 = second.distance_m[i];
    if (!std::isfinite(d1) || !std::isfinite(d2)) continue;
    double best_error = std::numeric_limits<double>::infinity(), best_d1 = 0, best_d2 = 0;
    for (int k1 = 0; k1 <= max_wraps; ++k1) {
      const double u1 = d1 + k1 * a1;
      if (u1 > config.max_range_m) break;
      const double k2 = std::max(0.0, std::round((u1 - d2) / a2));
      const double u2 = d2 + k2 * a2;
      const double error = std::abs(u1 - u2);
      if (error < best_error) {
        best_error = error;
        best_d1 = u1;
        best_d2 = u2;
      }
    }
    if (best_error > config.max_disagreement_m) {
      ++r.inconsistent;
      continue;
    }
    const double w1 = first.amplitude[i], w2 = second.amplitude[i];
    const double w = w1 + w2 > 0 ? w1 / (w1 + w2) : 0.5;
    r.distance_m[i] = static_cast<float>(w * best_d1 + (1 - w) * best_d2);
    ++r.valid;
  }
  r.status = r.valid > 0 ? TofStatus::kOk : TofStatus::kNoValidPixel;
  return r;
}

}  // namespace facet::sensor
