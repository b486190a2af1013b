// facet field: the field-robot pipeline over a frame sequence (seed 004): maps, canopy volume and
// one steering decision per frame.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "cli_common.hpp"
#include "facet/core/error.hpp"
#include "facet/field/field_sequence.hpp"
#include "facet/field/map_output.hpp"
#include "facet/field/raw_frames.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"

namespace facet::cli {
namespace {

struct FieldOptions {
  std::string dir;
  double voxel_m = field::FieldPipelineConfig{}.grid.voxel_size_m;
  std::string output_dir;
  std::string input = "auto";  // auto | pcd | raw
  std::string poses = "sim";   // sim | icp
  double frequency_hz = sensor::TofRawConfig{}.modulation_frequency_hz;
  bool json = false;
};

// poses.txt: one "t tx ty tz qx qy qz qw" line per frame (T_world_sensor); NaN is kept (the
// frame is then reported as bad_pose), anything unreadable is an error naming the line.
std::vector<Pose3> ReadPoses(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(path.string() + ": cannot read the poses (expected beside the frames)");
  std::vector<Pose3> poses;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::array<double, 8> v{};
    std::string token;
    std::size_t n = 0;
    while (s >> token && n < 8) {
      char* end = nullptr;
      v[n++] = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        throw UsageError(path.string() + ":" + std::to_string(number) + ": '" + token + "' is not a number");
    }
    if (n != 8 || s >> token)
      throw UsageError(path.string() + ":" + std::to_string(number) +
                       ": expected 8 numbers (t tx ty tz qx qy qz qw)");
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (q.coeffs().allFinite() && q.norm() > 0.5) q.normalize();
    Pose3 pose;
    pose.rotation = q;  // unnormalisable or NaN: the pipeline refuses the frame
    pose.translation = Eigen::Vector3d(v[1], v[2], v[3]);
    poses.push_back(pose);
  }
  return poses;
}

std::vector<std::filesystem::path> FrameFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> frames;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.starts_with("frame_") && entry.path().extension() == ".pcd")
      frames.push_back(entry.path());
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

// The poses of `frames` frames from poses.txt; with ICP and no poses.txt the chain starts at the
// identity (the other frames' given poses are not used).
std::vector<Pose3> PosesFor(const std::filesystem::path& dir, std::size_t frames, bool icp) {
  const auto poses_file = dir / "poses.txt";
  std::error_code ec;
  if (icp && !std::filesystem::exists(poses_file, ec)) {
    std::vector<Pose3> poses(frames, Pose3(Eigen::Quaterniond(NAN, NAN, NAN, NAN), Eigen::Vector3d::Zero()));
    poses[0] = Pose3();
    return poses;
  }
  std::vector<Pose3> poses = ReadPoses(poses_file);
  if (poses.size() != frames)
    throw UsageError(poses_file.string() + ": " + std::to_string(poses.size()) + " poses for " +
                     std::to_string(frames) + " frames");
  return poses;
}

CommandOutput RunField(const FieldOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!std::filesystem::is_directory(o.dir, ec)) throw UsageError(o.dir + ": not a folder of frames");
  if (o.input != "auto" && o.input != "pcd" && o.input != "raw")
    throw UsageError("field: --input '" + o.input + "' (valid: auto, pcd, raw)");
  if (o.poses != "sim" && o.poses != "icp") throw UsageError("field: --poses '" + o.poses + "' (valid: sim, icp)");
  if (!(o.frequency_hz >= 1e5 && o.frequency_hz <= 1e9))
    throw UsageError("field: --frequency " + Number(o.frequency_hz) + " is out of range 1e5..1e9 Hz");
  field::FieldPipelineConfig config;
  config.grid.voxel_size_m = o.voxel_m;
  config.poses = o.poses == "icp" ? field::PoseSource::kIcp : field::PoseSource::kGiven;
  if (!(o.voxel_m >= 0.005 && o.voxel_m <= 1.0))
    throw UsageError("field: --voxel " + Number(o.voxel_m) + " is out of range 0.005..1");
  // Raw phase images when the folder has them (auto) or when asked; decoded PCD frames otherwise.
  const std::vector<std::size_t> raw_frames = o.input == "pcd" ? std::vector<std::size_t>{}
                                                               : field::ListRawFrames(o.dir);
  const bool raw = !raw_frames.empty();
  if (o.input == "raw" && !raw) throw UsageError(o.dir + ": no frame_NNNNNN_m1.png phase images");
  const auto frames = raw ? std::vector<std::filesystem::path>{} : FrameFiles(o.dir);
  const std::size_t count = raw ? raw_frames.size() : frames.size();
  if (count == 0) throw UsageError(o.dir + ": no frame_*.pcd files and no frame_*_m1.png phase images");
  const std::vector<Pose3> poses = PosesFor(o.dir, count, config.poses == field::PoseSource::kIcp);
  const std::filesystem::path out_dir(o.output_dir);
  std::filesystem::create_directories(out_dir, ec);
  if (!std::filesystem::is_directory(out_dir, ec))
    throw IoError(o.output_dir + ": cannot create the output folder");

  Progress progress("field");
  const std::filesystem::path dir(o.dir);
  // A raw frame: its four phase images, and the simulator's PCD beside them for the truth.
  auto read_frame = [&](std::size_t i) {
    field::FieldFrame f;
    if (!raw) {
      f.cloud = io::ReadPcd(frames[i]);
      return f;
    }
    f.raw = field::ReadRawFrame(dir, raw_frames[i], o.frequency_hz);
    const auto camera = field::TofCameraForSize(f.raw->width, f.raw->height);
    if (!camera)
      throw UsageError(field::RawPhasePath(dir, raw_frames[i], 1).string() + ": no camera preset for " +
                       std::to_string(f.raw->width) + "x" + std::to_string(f.raw->height) +
                       " phase images (known: 204x204 CamCube 2.0, 176x144 SR-3000)");
    f.camera = *camera;
    const std::filesystem::path truth = field::FramePcdPath(dir, raw_frames[i]);
    if (std::filesystem::is_regular_file(truth, ec)) f.cloud = io::ReadPcd(truth);
    return f;
  };
  const field::FieldSequenceResult r = field::RunFieldFrames(
      read_frame, poses, config, [&progress](std::size_t done, std::size_t total) { progress.Update(done, total); });
  std::vector<std::filesystem::path> files = field::WriteColumnMaps(out_dir, r.maps.columns);
  files.push_back(out_dir / "decisions.csv");
  io::WriteFileAtomically(files.back(), r.decisions_csv);

  const double n = static_cast<double>(count);
  CommandOutput out;
  out.json = field::FieldSequenceJson(r, config);
  out.json["input"] = raw ? "raw" : "pcd";
  std::ostringstream summary;
  summary << "field: " << count << (raw ? " raw" : "") << " frames, canopy volume " << r.maps.columns.canopy_volume_m3 << " m³";
  if (r.truth)
    summary << " (truth " << r.truth_maps->canopy_volume_m3 << " m³), decisions right on "
            << 100.0 * static_cast<double>(r.correct) / n << " %";
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.string());
  out.json["files"] = names;
  out.json["time_ms"] = MillisecondsSince(start);
  summary << ", " << r.total.Total() / n << " ms per frame -> " << o.output_dir;
  out.summary = summary.str();
  return out;
}

}  // namespace

void RegisterField(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("field", "field-robot pipeline over a ToF frame sequence (seed 004)");
  auto o = std::make_shared<FieldOptions>();
  sub->add_option("DIR", o->dir,
                  "folder with poses.txt and frame_NNNNNN.pcd decoded frames or frame_NNNNNN_m1..m4.png "
                  "phase images (as written by facet simulate [--raw])")
      ->required();
  sub->add_option("--input", o->input, "auto | pcd | raw (default auto: raw when phase images are there)");
  sub->add_option("--frequency", o->frequency_hz,
                  "modulation frequency of raw frames [Hz] (default " + Number(o->frequency_hz) + ")");
  sub->add_option("--poses", o->poses,
                  "sim: poses.txt | icp: frame-to-frame ICP from the first pose (default " + o->poses + ")");
  sub->add_option("--voxel", o->voxel_m, "voxel edge [m] (default " + Number(o->voxel_m) + ")");
  sub->add_option("-o,--output", o->output_dir, "output folder: maps, columns.csv, decisions.csv")
      ->required();
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() -> CommandOutput { return RunField(*o); }; });
}

}  // namespace facet::cli
