#pragma once
/// \file Configurations of the simulated range sensors, with presets for the devices of the
/// papers. Frames: cameras use x right, y down, z forward (facet::CameraIntrinsics); lasers use
/// x forward, y left, z up, beams in the x–y plane with bearing counter-clockwise from +x.
#include <cstdint>
#include <string>

#include "facet/core/intrinsics.hpp"
#include "facet/sensor/noise.hpp"

namespace facet::sensor {

/// What a camera pixel measures.
enum class DepthKind : std::uint8_t {
  kRadial,  ///< distance D from the projection centre along the ray (ToF, seed 004 eq. 6)
  kAlongZ,  ///< depth z along the optical axis (Kinect-class structured light)
};

/// An ideal pinhole range camera. Defaults: SwissRanger SR-3000 (seed 000 table I: 176×144
/// pixels, 47.5°×39.6°; 7.5 m non-ambiguous range at 20 MHz modulation).
struct RangeCameraConfig {
  std::uint32_t width = 176;             ///< [px], > 0, nominal columns
  std::uint32_t height = 144;            ///< [px], > 0, nominal rows
  double horizontal_fov_deg = 47.5;      ///< [deg], (0, 180)
  double vertical_fov_deg = 39.6;        ///< [deg], (0, 180)
  double min_range_m = 0.3;              ///< [m], >= 0, nearer readings are invalid
  double max_range_m = 7.5;              ///< [m], > min_range_m, farther readings are invalid
  DepthKind depth = DepthKind::kRadial;  ///< what min/max range and the noise apply to
  bool amplitude = true;                 ///< fill cloud.intensity with a ToF amplitude image
  bool true_normals = false;             ///< fill cloud.normals with the true surface normals (see simulate.hpp)
  double frame_rate_hz = 25.0;           ///< [Hz], > 0, for time stamps of sequences
  std::uint32_t density = 1;             ///< [-], 1..64: K, K×K rays per nominal pixel (seed 000 §V)
  NoiseConfig noise;
};

/// SwissRanger SR-3000: the defaults of RangeCameraConfig.
RangeCameraConfig Sr3000Camera();
/// PMD CamCube 2.0 (seed 004 table 1): 204×204 pixels, 40°×40°, 0.3–7.5 m, 25 Hz.
RangeCameraConfig CamCube2Camera();
/// Kinect-class depth camera: 640×480, 57°×43°, depth z in 0.5–8 m, 30 Hz, no amplitude,
/// axial noise of Nguyen et al. 2012 (RangeNoiseModel::kKinectAxial).
RangeCameraConfig KinectCamera();

/// Intrinsics of the (density-scaled) image: width·K × height·K, ideal pinhole.
CameraIntrinsics IntrinsicsOf(const RangeCameraConfig& config);

/// A 2D laser scanner (SICK LMS class). Beam i has bearing −fov/2 + i·fov/(n − 1), n = beams·K
/// spacing (for 181 or 361 beams over 180° this is the CARMEN FLASER convention).
struct Laser2DConfig {
  std::uint32_t beams = 181;   ///< [-], >= 2, nominal beams
  double fov_deg = 180.0;      ///< [deg], (0, 360]
  double min_range_m = 0.02;   ///< [m], >= 0
  double max_range_m = 30.0;   ///< [m], > min_range_m, no return beyond
  double scan_rate_hz = 10.0;  ///< [Hz], > 0
  std::uint32_t density = 1;   ///< [-], 1..64: (beams − 1)·K + 1 beams
  bool true_normals = false;   ///< fill cloud.normals with the true surface normals (see simulate.hpp)
  NoiseConfig noise;
};

/// A 2D laser pitched through tilt angles (seed 003's 3D scanner): row v is the scan taken at
/// elevation tilt_min + v·(tilt_max − tilt_min)/(rows − 1) of the forward beam, column u is beam u.
struct Laser3DConfig {
  Laser2DConfig scan;             ///< the 2D laser that is tilted
  std::uint32_t tilt_steps = 91;  ///< [-], >= 2, nominal rows (times K with scan.density)
  double tilt_min_deg = -45.0;    ///< [deg], (-90, tilt_max_deg)
  double tilt_max_deg = 45.0;     ///< [deg], (tilt_min_deg, 90)
  double scan_rate_hz = 0.5;      ///< [Hz], > 0, full 3D scans per second
};

/// Each throws std::invalid_argument naming the field and value.
void Validate(const RangeCameraConfig& config);
void Validate(const Laser2DConfig& config);
void Validate(const Laser3DConfig& config);

/// Beams of a (density-scaled) 2D laser, its first bearing and its increment [rad].
std::uint32_t BeamCount(const Laser2DConfig& config);
double FirstBearingRad(const Laser2DConfig& config);
double BearingIncrementRad(const Laser2DConfig& config);
/// Rows of a 3D laser and the elevation of row v [rad].
std::uint32_t TiltRows(const Laser3DConfig& config);
double TiltRad(const Laser3DConfig& config, std::uint32_t row);

}  // namespace facet::sensor
