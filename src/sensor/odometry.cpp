#include "facet/sensor/odometry.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace facet::sensor {

void Validate(const OdometryNoiseConfig& c) {
  auto require = [](double value, const char* field) {
    if (!(value >= 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string("OdometryNoiseConfig.") + field + " = " +
                                  std::to_string(value) + " must be >= 0");
  };
  require(c.translation_sigma_per_m, "translation_sigma_per_m");
  require(c.rotation_sigma_rad_per_m, "rotation_sigma_rad_per_m");
  require(c.rotation_sigma_per_rad, "rotation_sigma_per_rad");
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
    const double length = std::hypot(step.x, step.y);
    const double sigma_t = config.translation_sigma_per_m * length;
    const double sigma_r =
        config.rotation_sigma_rad_per_m * length + config.rotation_sigma_per_rad * std::abs(step.theta);
    const Pose2 noisy(step.x + sigma_t * gauss(rng), step.y + sigma_t * gauss(rng),
                      step.theta + sigma_r * gauss(rng));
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
