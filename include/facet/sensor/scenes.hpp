#pragma once
/// \file The synthetic scenes of the simulator, each with its Config and a smooth default path.
///
/// Paths are T_world_body poses (body: x forward, y left, z up, at the sensor's centre), looking
/// along the path. Frames are evenly spaced over the whole path, but never more than
/// max_step_m apart: a short sequence covers the start of the path with overlapping views.
/// Use CameraPose() to turn a body pose into a camera pose (x right, y down, z forward); lasers
/// use the body pose as it is.
#include <cstdint>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/sensor/scene.hpp"

namespace facet::sensor {

/// Seed 000 §V: three walls seen by a virtual range sensor at the origin looking along +x: a back
/// wall at x = distance_m and two side walls at y = ±width_m/2 from x = 0 to the back wall, tall
/// enough that an SR-3000 at the default distance sees only walls (every ray hits).
/// plane_id = object_id: 1 back, 2 left (+y), 3 right (−y); class 1.
struct ThreeWallsConfig {
  double distance_m = 4.0;  ///< [m], > 0, sensor to back wall
  double width_m = 3.0;     ///< [m], > 0, between the side walls
  double height_m = 4.0;    ///< [m], > 0, walls span z in [−height/2, height/2] around the sensor
  double travel_m = 1.0;    ///< [m], >= 0, length of the path (forward)
  double max_step_m = 0.1;  ///< [m], > 0, most distance between consecutive frames
};
Scene MakeThreeWalls(const ThreeWallsConfig& config);
std::vector<Pose3> ThreeWallsPath(const ThreeWallsConfig& config, std::size_t frames);

/// A room x ∈ [0, length], y ∈ [0, width], z ∈ [0, height]: floor (plane/object 1), ceiling (2),
/// walls x = 0 (3), x = length (4, with an OPEN DOOR: a gap reaching the floor, nothing behind),
/// y = 0 (5), y = width (6, with a window hole). A box on the floor (object 7, planes 7..12) and a
/// table (object 8: top = planes 13..18, class 1; four cylindrical legs, plane 0, class 2).
struct RoomConfig {
  double length_m = 6.0;         ///< [m], > 3
  double width_m = 4.0;          ///< [m], > 2.5
  double height_m = 2.6;         ///< [m], > door_height_m
  double door_center_y_m = 2.0;  ///< [m], door centre along the x = length wall
  double door_width_m = 0.9;     ///< [m], > 0
  double door_height_m = 2.0;    ///< [m], > 0
  double sensor_height_m = 1.2;  ///< [m], height of the path
  double max_step_m = 0.1;       ///< [m], > 0, most distance between consecutive frames
};
Scene MakeRoom(const RoomConfig& config);
std::vector<Pose3> RoomPath(const RoomConfig& config, std::size_t frames);

/// A corridor x ∈ [0, length], y ∈ [−width/2, width/2], z ∈ [0, height]: floor (1), ceiling (2),
/// end walls x = 0 (3) and x = length (4), left wall y > 0 (5), right wall (6). Doors every
/// door_spacing_m, alternating sides; pairs alternate open (a gap, nothing behind) and closed
/// (a door leaf recessed by door_recess_m with jambs and lintel: one object per door, ids from 7).
struct CorridorConfig {
  double length_m = 30.0;        ///< [m], > 2·door_spacing_m
  double width_m = 2.0;          ///< [m], > 0
  double height_m = 2.5;         ///< [m], > door_height_m
  double door_spacing_m = 5.0;   ///< [m], > door_width_m
  double door_width_m = 0.9;     ///< [m], > 0
  double door_height_m = 2.0;    ///< [m], > 0
  double door_recess_m = 0.1;    ///< [m], > 0
  double sensor_height_m = 1.2;  ///< [m]
  double max_step_m = 0.1;       ///< [m], > 0, most distance between consecutive frames
};
Scene MakeCorridor(const CorridorConfig& config);
std::vector<Pose3> CorridorPath(const CorridorConfig& config, std::size_t frames);

/// Crop rows along x on gently undulating ground (triangulated height field z = A·sin(2πx/λ)·
/// cos(2πy/λ′), object 1, class 1, plane 0 because it is not one plane). Each plant is one object
/// (ids from 2), class 3: a stem and branches (thin cylinders) and leaves (small spheres), laid
/// out from `layout_seed`. The path runs down the middle between two rows, pitched down.
struct FieldRowsConfig {
  std::uint32_t rows = 6;            ///< [-], >= 1
  double row_length_m = 20.0;        ///< [m], > 0
  double row_spacing_m = 0.75;       ///< [m], > 0
  double plant_spacing_m = 0.3;      ///< [m], > 0
  double plant_height_m = 0.5;       ///< [m], > 0, mean
  double ground_amplitude_m = 0.05;  ///< [m], >= 0, A
  double ground_wavelength_m = 5.0;  ///< [m], > 0, λ
  double tile_m = 0.5;               ///< [m], > 0, edge of the ground triangles' grid
  double sensor_height_m = 1.0;      ///< [m], above the ground at the path
  double sensor_pitch_deg = 30.0;    ///< [deg], downward tilt of the sensor
  double max_step_m = 0.1;           ///< [m], > 0, most distance between consecutive frames
  std::uint64_t layout_seed = 1;     ///< plant positions and shapes
  /// [-], <= 1000: fence posts per side beside the outer rows, joined by two wires (labelled
  /// linear, for terrain classification); 0 = no fence.
  std::uint32_t fence_posts = 0;
};
Scene MakeFieldRows(const FieldRowsConfig& config);
std::vector<Pose3> FieldRowsPath(const FieldRowsConfig& config, std::size_t frames);
/// Height of the ideal (smooth) ground at (x, y) [m].
double FieldGroundHeight(const FieldRowsConfig& config, double x_m, double y_m);

/// Each throws std::invalid_argument naming the field and value.
void Validate(const ThreeWallsConfig& config);
void Validate(const RoomConfig& config);
void Validate(const CorridorConfig& config);
void Validate(const FieldRowsConfig& config);

/// T_world_camera for a camera (x right, y down, z forward) mounted at the body pose, looking
/// along body +x.
Pose3 CameraPose(const Pose3& T_world_body);

/// Body poses along a straight line from `start` to `end` with a lateral offset
/// sway_m·(1 − cos(2π·sway_periods·s)) towards the left (zero with zero slope at s = 0, so frame
/// 0 looks straight along the line), heading along the path's tangent, pitched down by
/// pitch_rad. Frame i at s = i·min(1 / (frames − 1), max_step_m / |end − start|).
std::vector<Pose3> SwayPath(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double sway_m,
                            double sway_periods, double pitch_rad, std::size_t frames, double max_step_m);

}  // namespace facet::sensor
