// facet simulate: frames of a simulated range sensor over a synthetic scene, with ground truth.
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli_common.hpp"
#include "facet/core/error.hpp"
#include "facet/field/raw_frames.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/carmen.hpp"
#include "facet/io/pcd.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/scanmatch/sweep3d.hpp"
#include "facet/sensor/odometry.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "facet/sensor/tof.hpp"

namespace facet::cli {
namespace {

constexpr std::array<const char*, 5> kSensors{"sr3000", "camcube", "kinect", "laser2d", "laser3d"};
constexpr std::array<const char*, 5> kScenes{"three-walls", "room", "corridor", "field-rows", "field-fence"};
constexpr std::uint64_t kMaxRaysPerFrame = 110'000'000;  // SR-3000 at density 64: 103.8 M

struct SimulateOptions {
  std::string sensor;
  std::string scene;
  long long frames = 1;
  std::uint64_t seed = 1;
  long long density = 1;
  std::string output_dir;
  bool noiseless = false;
  bool true_normals = false;  // normal_x/y/z fields with the hit surfaces' normals
  bool raw = false;  // also the four phase images per frame (ToF cameras)
  bool up_laser = false;  // laser2d: also the upward laser (seed 001 §2.3) -> up.log
  bool json = false;  // read by main.cpp through the option itself
};

template <std::size_t N>
void RequireOneOf(const std::string& value, const std::array<const char*, N>& valid, const char* what) {
  std::string list;
  for (const char* v : valid) {
    if (value == v) return;
    list += list.empty() ? v : std::string(", ") + v;
  }
  throw UsageError("simulate: unknown " + std::string(what) + " '" + value + "' (valid: " + list + ")");
}

struct SceneAndPath {
  sensor::Scene scene;
  std::vector<Pose3> body_poses;  // T_world_body per frame
};

SceneAndPath BuildScene(const SimulateOptions& o) {
  const auto n = static_cast<std::size_t>(o.frames);
  if (o.scene == "three-walls") {
    const sensor::ThreeWallsConfig c;
    return {sensor::MakeThreeWalls(c), sensor::ThreeWallsPath(c, n)};
  }
  if (o.scene == "room") {
    const sensor::RoomConfig c;
    return {sensor::MakeRoom(c), sensor::RoomPath(c, n)};
  }
  if (o.scene == "corridor") {
    const sensor::CorridorConfig c;
    return {sensor::MakeCorridor(c), sensor::CorridorPath(c, n)};
  }
  sensor::FieldRowsConfig c;
  c.layout_seed = o.seed;
  if (o.scene == "field-fence") c.fence_posts = 9;  // the field rows with a fence (linear class)
  return {sensor::MakeFieldRows(c), sensor::FieldRowsPath(c, n)};
}

std::string FrameName(std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06zu.pcd", i);
  return name;
}


CommandOutput RunSimulate(const SimulateOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  RequireOneOf(o.sensor, kSensors, "sensor");
  RequireOneOf(o.scene, kScenes, "scene");
  if (o.frames < 1 || o.frames > 100000)
    throw UsageError("simulate: --frames " + std::to_string(o.frames) + " is out of range 1..100000");
  if (o.density < 1 || o.density > 64)
    throw UsageError("simulate: --density " + std::to_string(o.density) + " is out of range 1..64");
  if (o.raw && o.sensor != "camcube" && o.sensor != "sr3000")
    throw UsageError("simulate: --raw needs a ToF camera (camcube or sr3000), not " + o.sensor);
  if (o.raw && o.density != 1)
    throw UsageError("simulate: --raw writes the camera's own pixels: --density must be 1");
  const std::filesystem::path dir(o.output_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw IoError(o.output_dir + ": cannot create the output folder");

  const auto density = static_cast<std::uint32_t>(o.density);
  sensor::RangeCameraConfig camera = o.sensor == "camcube"  ? sensor::CamCube2Camera()
                                     : o.sensor == "kinect" ? sensor::KinectCamera()
                                                            : sensor::Sr3000Camera();
  camera.density = density;
  sensor::Laser3DConfig laser3d;
  laser3d.scan.density = density;
  sensor::Laser2DConfig laser2d = laser3d.scan;
  camera.true_normals = laser3d.scan.true_normals = laser2d.true_normals = o.true_normals;
  if (o.noiseless) {
    camera.noise = sensor::Noiseless();
    laser2d.noise = laser3d.scan.noise = sensor::Noiseless();
  }
  const bool is_camera = o.sensor != "laser2d" && o.sensor != "laser3d";
  const double rate_hz = is_camera               ? camera.frame_rate_hz
                         : o.sensor == "laser2d" ? laser2d.scan_rate_hz
                                                 : laser3d.scan_rate_hz;

  // About 140 bytes of memory per ray (simulation buffers, cloud, PCD encoding): refuse frames
  // that cannot fit rather than be killed by the OOM killer half-way.
  const std::uint64_t rays = is_camera ? std::uint64_t{camera.width} * camera.height * density * density
                             : o.sensor == "laser2d"
                                 ? std::uint64_t{sensor::BeamCount(laser2d)}
                                 : std::uint64_t{sensor::BeamCount(laser3d.scan)} * sensor::TiltRows(laser3d);
  if (rays > kMaxRaysPerFrame)
    throw UsageError("simulate: --density " + std::to_string(o.density) + " gives " + std::to_string(rays) +
                     " rays per frame for " + o.sensor + ", above the limit of " +
                     std::to_string(kMaxRaysPerFrame));
  SceneAndPath setup = BuildScene(o);
  const sensor::RayCaster caster(std::move(setup.scene));
  std::vector<std::string> files;
  std::vector<io::StampedPose> poses;
  if (o.up_laser && o.sensor != "laser2d") throw UsageError("simulate: --up-laser needs --sensor laser2d");
  io::CarmenLog log, up_log;
  std::vector<Pose2> planar;
  std::vector<double> times;
  std::size_t points = 0, valid = 0;
  Progress progress("simulate");
  for (std::size_t i = 0; i < setup.body_poses.size(); ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const Pose3 T_world_sensor = is_camera ? sensor::CameraPose(setup.body_poses[i]) : setup.body_poses[i];
    const std::uint64_t frame_seed = sensor::FrameSeed(o.seed, i);
    PointCloud cloud;
    if (is_camera) {
      cloud = sensor::SimulateRangeCamera(caster, camera, T_world_sensor, frame_seed);
    } else if (o.sensor == "laser3d") {
      cloud = sensor::SimulateLaser3D(caster, laser3d, T_world_sensor, frame_seed);
    } else {
      sensor::Laser2DFrame frame = sensor::SimulateLaser2D(caster, laser2d, T_world_sensor, frame_seed);
      frame.scan.timestamp_s = t;
      if (o.up_laser) {  // mounted on the robot at floor level below the horizontal laser
        const Pose3 T_world_up = Pose3::FromPose2(frame.scan.robot_pose) * scanmatch::DefaultUpwardLaserMount();
        sensor::Laser2DFrame up = sensor::SimulateLaser2D(caster, laser2d, T_world_up, frame_seed ^ 0x5550ull);
        up.scan.timestamp_s = t;
        up.scan.robot_pose = up.scan.odometry_pose = frame.scan.robot_pose;
        up_log.scans.push_back(std::move(up.scan));
      }
      log.scans.push_back(std::move(frame.scan));
      planar.push_back(log.scans.back().robot_pose);
      times.push_back(t);
      cloud = std::move(frame.cloud);
    }
    const std::filesystem::path file = dir / FrameName(i);
    io::WritePcd(file, cloud, io::PcdEncoding::kBinaryCompressed);
    files.push_back(file.string());
    if (o.raw) {  // the PCD stays beside the phase images: it carries the ground truth
      const sensor::TofRawConfig raw_config;  // 20 MHz, both cameras' default
      field::WriteRawFrame(dir, i, sensor::SimulateTofRaw(cloud, raw_config, frame_seed));
      for (int k = 1; k <= 4; ++k) files.push_back(field::RawPhasePath(dir, i, k).string());
    }
    points += cloud.size();
    valid += cloud.CountValid();
    poses.push_back({t, T_world_sensor});
    progress.Update(i + 1, setup.body_poses.size());
  }
  const std::filesystem::path poses_file = dir / "poses.txt";
  io::WriteTumTrajectory(poses_file, poses);
  files.push_back(poses_file.string());
  if (o.sensor == "laser2d") {
    // Odometry drifts from the true poses (FLASER carries both); seeded apart from the frames.
    log.odometry = sensor::SimulateOdometry(planar, times, sensor::OdometryNoiseConfig{},
                                            sensor::FrameSeed(o.seed, 0xFFFFFFFFull));
    for (std::size_t i = 0; i < log.scans.size(); ++i) log.scans[i].odometry_pose = log.odometry[i].pose;
    const std::filesystem::path log_file = dir / "scans.log";
    io::WriteCarmenLog(log_file, log);
    files.push_back(log_file.string());
    if (o.up_laser) {
      const std::filesystem::path up_file = dir / "up.log";
      io::WriteCarmenLog(up_file, up_log);
      files.push_back(up_file.string());
    }
  }

  CommandOutput out;
  const double ms = MillisecondsSince(start);
  out.json = {{"sensor", o.sensor}, {"scene", o.scene}, {"frames", o.frames}, {"points", points},
              {"valid", valid},     {"files", files},   {"time_ms", ms}};
  out.json["seed"] = o.seed;
  out.json["density"] = o.density;
  if (o.raw) out.json["modulation_frequency_hz"] = sensor::TofRawConfig{}.modulation_frequency_hz;
  if (is_camera) {  // PCD cannot carry intrinsics: report those of every frame here
    const CameraIntrinsics k = sensor::IntrinsicsOf(camera);
    out.json["intrinsics"] = {{"width", k.width}, {"height", k.height}, {"fx", k.fx},
                              {"fy", k.fy},       {"cx", k.cx},         {"cy", k.cy}};
  }
  std::ostringstream summary;
  summary << "simulated " << o.frames << " frame(s) of " << o.sensor << " in " << o.scene << ": " << points
          << " points (" << valid << " valid) -> " << o.output_dir << " in " << static_cast<long long>(ms)
          << " ms";
  out.summary = summary.str();
  return out;
}

}  // namespace

void RegisterSimulate(CLI::App& app, Action& action) {
  CLI::App* sub =
      app.add_subcommand("simulate", "simulate a range sensor over a synthetic scene (with ground truth)");
  auto o = std::make_shared<SimulateOptions>();
  sub->add_option("--sensor", o->sensor, "sr3000 | camcube | kinect | laser2d | laser3d")->required();
  sub->add_option("--scene", o->scene, "three-walls | room | corridor | field-rows | field-fence")->required();
  sub->add_option("--frames", o->frames, "frames along the scene's path, 1..100000 (default 1)");
  sub->add_option("--seed", o->seed, "seed of all randomness (default 1)");
  sub->add_option("--density", o->density, "K: K×K rays per nominal pixel (K× beams and tilt rows), 1..64");
  sub->add_option("-o,--output", o->output_dir, "output folder (created if missing)")->required();
  sub->add_flag("--up-laser", o->up_laser,
                "laser2d: also an upward laser across the direction of travel (seed 001 §2.3) -> up.log");
  sub->add_flag("--true-normals", o->true_normals,
                "also write the true surface normal of every point with ground truth (normal_x/y/z; NaN elsewhere)");
  sub->add_flag("--noiseless", o->noiseless, "no range noise, outliers, mixed pixels or amplitude noise");
  sub->add_flag("--raw", o->raw,
                "camcube/sr3000: also write the four 16-bit PNG phase images frame_N_m1..m4.png of each frame (" +
                    Number(sensor::TofRawConfig{}.modulation_frequency_hz / 1e6) + " MHz)");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() -> CommandOutput { return RunSimulate(*o); }; });
}

}  // namespace facet::cli
