#include "facet/sensor/odometry.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"

namespace facet::sensor {

void Validate(const OdometryNoiseConfig& c) {
  const char* n = "OdometryNoiseConfig";
  const auto nonnegative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  RequireConfig(n, nonnegative(c.translation_sigma_m_per_sqrt_m), "translation_sigma_m_per_sqrt_m",
                c.translation_sigma_m_per_sqrt_m, "finite and >= 0");
  RequireConfig(n, nonnegative(c.rotation_sigma_rad_per_sqrt_m), "rotation_sigma_rad_per_sqrt_m",
                c.rotation_sigma_rad_per_sqrt_m, "finite and >= 0");
  RequireConfig(n, nonnegative(c.rotation_sigma_rad_per_sqrt_rad), "rotation_sigma_rad_per_sqrt_rad",
                c.rotation_sigma_rad_per_sqrt_rad, "finite and >= 0");
}

OdometryStepSigma StepSigma(const OdometryNoiseConfig& c, const Pose2& step) {
  const double length = std::hypot(step.x, step.y), turn = std::abs(step.theta);
  const double a = c.rotation_sigma_rad_per_sqrt_m, b = c.rotation_sigma_rad_per_sqrt_rad;
  return {c.translation_sigma_m_per_sqrt_m * std::sqrt(length), std::sqrt(a * a * length + b * b * turn)};
}

OdometryNoiseConfig Scaled(OdometryNoiseConfig c, double factor) {
  c.translation_sigma_m_per_sqrt_m *= factor;
  c.rotation_sigma_rad_per_sqrt_m *= factor;
  c.rotation_sigma_rad_per_sqrt_rad *= factor;
  return c;
}

std::vector<OdometryReading> SimulateOdometry(const std::vector<Pose2>& truth,
                                              const std::vector<double>& timestamps_s,
                                              const OdometryNoiseConfig& config, std::uint64_t seed) {
  Validate(config);
  if (truth.size() != timestamps_s.size())
    throw std::invalid_argument("SimulateOdometry: " + std::to_string(truth.size()) + " poses but " +
                                std::to_string(timestamps_s.size()) + " timestamps");
  std::vector<OdometryReading> readings;
  readings.reserve(truth.size());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    OdometryReading r;
    r.timestamp_s = timestamps_s[i];
    if (i == 0) {
      r.pose = truth[0];
      readings.push_back(r);
      continue;
    }
    const Pose2 step = truth[i - 1].Inverse() * truth[i];
    const OdometryStepSigma sigma = StepSigma(config, step);
    const Pose2 noisy(step.x + sigma.translation_m * gauss(rng), step.y + sigma.translation_m * gauss(rng),
                      step.theta + sigma.rotation_rad * gauss(rng));
    r.pose = readings.back().pose * noisy;
    const double dt = timestamps_s[i] - timestamps_s[i - 1];
    if (dt > 0.0) {
      r.velocity_mps = std::hypot(noisy.x, noisy.y) / dt;
      r.turn_rate_radps = noisy.theta / dt;
    }
    readings.push_back(r);
  }
  return readings;
}

Pose2 PlanarPose(const Pose3& pose) {
  const Eigen::Vector3d forward = pose.rotation * Eigen::Vector3d::UnitX();
  return Pose2(pose.translation.x(), pose.translation.y(), std::atan2(forward.y(), forward.x()));
}

}  // namespace facet::sensor
