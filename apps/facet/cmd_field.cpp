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
#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"

namespace facet::cli {
namespace {

struct FieldOptions {
  std::string dir;
  double voxel_m = field::FieldPipelineConfig{}.grid.voxel_size_m;
  std::string output_dir;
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

CommandOutput RunField(const FieldOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!std::filesystem::is_directory(o.dir, ec)) throw UsageError(o.dir + ": not a folder of frames");
  field::FieldPipelineConfig config;
  config.grid.voxel_size_m = o.voxel_m;
  if (!(o.voxel_m >= 0.005 && o.voxel_m <= 1.0))
    throw UsageError("field: --voxel " + Number(o.voxel_m) + " is out of range 0.005..1");
  const auto frames = FrameFiles(o.dir);
  if (frames.empty()) throw UsageError(o.dir + ": no frame_*.pcd files");
  const auto poses_file = std::filesystem::path(o.dir) / "poses.txt";
  const std::vector<Pose3> poses = ReadPoses(poses_file);
  if (poses.size() != frames.size())
    throw UsageError(poses_file.string() + ": " + std::to_string(poses.size()) + " poses for " +
                     std::to_string(frames.size()) + " frames");
  const std::filesystem::path out_dir(o.output_dir);
  std::filesystem::create_directories(out_dir, ec);
  if (!std::filesystem::is_directory(out_dir, ec))
    throw IoError(o.output_dir + ": cannot create the output folder");

  Progress progress("field");
  const field::FieldSequenceResult r = field::RunFieldSequence(
      [&frames](std::size_t i) { return io::ReadPcd(frames[i]); }, poses, config,
      [&progress](std::size_t done, std::size_t total) { progress.Update(done, total); });
  std::vector<std::filesystem::path> files = field::WriteColumnMaps(out_dir, r.maps.columns);
  files.push_back(out_dir / "decisions.csv");
  io::WriteFileAtomically(files.back(), r.decisions_csv);

  const double n = static_cast<double>(frames.size());
  CommandOutput out;
  out.json = field::FieldSequenceJson(r, config);
  std::ostringstream summary;
  summary << "field: " << frames.size() << " frames, canopy volume " << r.maps.columns.canopy_volume_m3 << " m³";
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
  sub->add_option("DIR", o->dir, "folder with frame_*.pcd and poses.txt (as written by facet simulate)")
      ->required();
  sub->add_option("--voxel", o->voxel_m, "voxel edge [m] (default " + Number(o->voxel_m) + ")");
  sub->add_option("-o,--output", o->output_dir, "output folder: maps, columns.csv, decisions.csv")
      ->required();
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() -> CommandOutput { return RunField(*o); }; });
}

}  // namespace facet::cli
