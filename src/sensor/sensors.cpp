#include "facet/sensor/sensors.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"
#include "facet/core/angles.hpp"

namespace facet::sensor {
namespace {

constexpr std::uint32_t kMaxDensity = 64;

}  // namespace

RangeCameraConfig Sr3000Camera() { return RangeCameraConfig{}; }

RangeCameraConfig CamCube2Camera() {
  RangeCameraConfig c;
  c.width = 204;
  c.height = 204;
  c.horizontal_fov_deg = 40.0;
  c.vertical_fov_deg = 40.0;
  c.min_range_m = 0.3;
  c.max_range_m = 7.5;
  c.frame_rate_hz = 25.0;
  return c;
}

RangeCameraConfig KinectCamera() {
  RangeCameraConfig c;
  c.width = 640;
  c.height = 480;
  c.horizontal_fov_deg = 57.0;
  c.vertical_fov_deg = 43.0;
  c.min_range_m = 0.5;
  c.max_range_m = 8.0;
  c.depth = DepthKind::kAlongZ;
  c.amplitude = false;
  c.frame_rate_hz = 30.0;
  c.noise.model = RangeNoiseModel::kKinectAxial;
  c.noise.mixed_pixel_probability = 0.2;
  return c;
}

CameraIntrinsics IntrinsicsOf(const RangeCameraConfig& c) {
  return CameraIntrinsics::FromFieldOfView(c.width * c.density, c.height * c.density,
                                           c.horizontal_fov_deg * kDegToRad, c.vertical_fov_deg * kDegToRad);
}

void Validate(const RangeCameraConfig& c) {
  const std::string n = "RangeCameraConfig";
  RequireConfig(n, c.width > 0 && c.width <= 100000, "width", c.width, "in 1..100000");
  RequireConfig(n, c.height > 0 && c.height <= 100000, "height", c.height, "in 1..100000");
  RequireConfig(n, c.horizontal_fov_deg > 0.0 && c.horizontal_fov_deg < 180.0, "horizontal_fov_deg",
                c.horizontal_fov_deg, "in (0, 180)");
  RequireConfig(n, c.vertical_fov_deg > 0.0 && c.vertical_fov_deg < 180.0, "vertical_fov_deg",
                c.vertical_fov_deg, "in (0, 180)");
  RequireConfig(n, c.min_range_m >= 0.0 && std::isfinite(c.min_range_m), "min_range_m", c.min_range_m,
                ">= 0");
  RequireConfig(n, c.max_range_m > c.min_range_m && std::isfinite(c.max_range_m), "max_range_m",
                c.max_range_m, "> min_range_m and finite");
  RequireConfig(n, c.frame_rate_hz > 0.0 && std::isfinite(c.frame_rate_hz), "frame_rate_hz", c.frame_rate_hz,
                "> 0");
  RequireConfig(n, c.density >= 1 && c.density <= kMaxDensity, "density", c.density, "in 1..64");
  Validate(c.noise);
}

void Validate(const Laser2DConfig& c) {
  const std::string n = "Laser2DConfig";
  RequireConfig(n, c.beams >= 2 && c.beams <= 100000, "beams", c.beams, "in 2..100000");
  RequireConfig(n, c.fov_deg > 0.0 && c.fov_deg <= 360.0, "fov_deg", c.fov_deg, "in (0, 360]");
  RequireConfig(n, c.min_range_m >= 0.0 && std::isfinite(c.min_range_m), "min_range_m", c.min_range_m,
                ">= 0");
  RequireConfig(n, c.max_range_m > c.min_range_m && std::isfinite(c.max_range_m), "max_range_m",
                c.max_range_m, "> min_range_m and finite");
  RequireConfig(n, c.scan_rate_hz > 0.0 && std::isfinite(c.scan_rate_hz), "scan_rate_hz", c.scan_rate_hz,
                "> 0");
  RequireConfig(n, c.density >= 1 && c.density <= kMaxDensity, "density", c.density, "in 1..64");
  Validate(c.noise);
}

void Validate(const Laser3DConfig& c) {
  const std::string n = "Laser3DConfig";
  Validate(c.scan);
  RequireConfig(n, c.tilt_steps >= 2 && c.tilt_steps <= 65535 && TiltRows(c) <= 65535, "tilt_steps",
                c.tilt_steps, ">= 2, with (tilt_steps - 1)·density + 1 <= 65535 rows (ring is 16-bit)");
  RequireConfig(n, c.tilt_min_deg > -90.0 && c.tilt_min_deg < c.tilt_max_deg, "tilt_min_deg", c.tilt_min_deg,
                "in (-90, tilt_max_deg)");
  RequireConfig(n, c.tilt_max_deg < 90.0, "tilt_max_deg", c.tilt_max_deg, "< 90");
  RequireConfig(n, c.scan_rate_hz > 0.0 && std::isfinite(c.scan_rate_hz), "scan_rate_hz", c.scan_rate_hz,
                "> 0");
}

std::uint32_t BeamCount(const Laser2DConfig& c) { return (c.beams - 1) * c.density + 1; }

double FirstBearingRad(const Laser2DConfig& c) { return -0.5 * c.fov_deg * kDegToRad; }

double BearingIncrementRad(const Laser2DConfig& c) {
  return c.fov_deg * kDegToRad / static_cast<double>(BeamCount(c) - 1);
}

std::uint32_t TiltRows(const Laser3DConfig& c) { return (c.tilt_steps - 1) * c.scan.density + 1; }

double TiltRad(const Laser3DConfig& c, std::uint32_t row) {
  const double step = (c.tilt_max_deg - c.tilt_min_deg) / static_cast<double>(TiltRows(c) - 1);
  return (c.tilt_min_deg + step * row) * kDegToRad;
}

}  // namespace facet::sensor
