// facet demo: the main job on generated data (and a real SR4000 frame where ../shared/data has
// one): a simulated SR-3000 frame of a room, a short simulated sequence through it, each run
// through `facet run`, and an index page linking the reports.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::cli {
namespace {

struct DemoOptions {
  std::string output_dir = "facet-demo";
  std::string shared_dir;  // empty: $FACET_SHARED_DATA_DIR, else ../shared/data
  std::size_t frames = 4;
  std::uint64_t seed = 1;
  bool quiet = false, json = false;
};

// Frames of the simulated SR-3000 walking through the room (seed 000's sensor), with poses.txt.
void SimulateRoom(const std::filesystem::path& dir, std::size_t frames, std::uint64_t seed) {
  std::filesystem::create_directories(dir);
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  const sensor::RangeCameraConfig camera = sensor::Sr3000Camera();
  std::vector<io::StampedPose> poses;
  const std::vector<Pose3> path = sensor::RoomPath(room, frames);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Pose3 T_world_sensor = sensor::CameraPose(path[i]);
    const PointCloud cloud = sensor::SimulateRangeCamera(caster, camera, T_world_sensor, sensor::FrameSeed(seed, i));
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06zu.pcd", i);
    io::WritePcd(dir / name, cloud);
    poses.push_back({static_cast<double>(i) / camera.frame_rate_hz, T_world_sensor});
  }
  io::WriteTumTrajectory(dir / "poses.txt", poses);
}

// The first SR4000 frame of ../shared/data/sr4000-tof-frames, if that folder exists.
std::optional<std::filesystem::path> RealSr4000Frame(const DemoOptions& o) {
  std::filesystem::path shared = o.shared_dir;
  if (shared.empty()) {
    const char* env = std::getenv("FACET_SHARED_DATA_DIR");
    shared = env != nullptr && *env != '\0' ? std::filesystem::path(env) : std::filesystem::path("../shared/data");
  }
  const std::filesystem::path dir = shared / "sr4000-tof-frames";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
  std::vector<std::filesystem::path> frames;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec); !ec && it != std::filesystem::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file() && it->path().extension() == ".dat") frames.push_back(it->path());
  if (frames.empty()) return std::nullopt;
  std::sort(frames.begin(), frames.end());
  return frames.front();
}

struct DemoRun {
  std::string title;
  std::filesystem::path input;
  std::string folder;  // below the output folder
  pipeline::RunResult result;
};

std::string Count(const pipeline::RunResult& r, const char* stage, const char* key) {
  const pipeline::StageReport* s = r.Find(stage);
  if (s == nullptr || !s->summary.contains(key)) return "–";
  return s->summary.at(key).dump();
}

std::string IndexHtml(const std::vector<DemoRun>& runs) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Facet demo</title><style>"
       "body{font-family:system-ui,sans-serif;margin:28px;color:#1d2230}td,th{padding:6px 12px;border-bottom:1px solid "
       "#e3e5ea;text-align:left}</style></head><body><h1>Facet demo</h1><table><tr><th>run</th><th>input</th>"
       "<th>planes</th><th>polygons</th><th>status</th><th>report</th></tr>\n";
  for (const DemoRun& r : runs)
    h << "<tr><td>" << r.title << "</td><td>" << r.input.string() << "</td><td>" << Count(r.result, "planes", "plane_count")
      << "</td><td>" << Count(r.result, "polygons", "polygons") << "</td><td>" << (r.result.ok() ? "ok" : "a stage failed")
      << "</td><td><a href=\"" << r.folder << "/report.html\">" << r.folder << "/report.html</a></td></tr>\n";
  h << "</table></body></html>\n";
  return h.str();
}

CommandOutput RunDemo(const DemoOptions& o) {
  if (o.frames < 2 || o.frames > 50) throw UsageError("demo: --frames must be in 2..50");
  const std::filesystem::path out(o.output_dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) throw IoError(o.output_dir + ": cannot create the output folder");
  const std::filesystem::path sequence = out / "data" / "room-sr3000";
  SimulateRoom(sequence, o.frames, o.seed);

  std::vector<DemoRun> runs;
  runs.push_back({"simulated SR-3000 frame of a room (ground truth: plane_id)", sequence / "frame_000000.pcd", "room", {}});
  runs.push_back({"simulated SR-3000 sequence through the room (ground truth: poses.txt)", sequence, "room-sequence", {}});
  if (const auto real = RealSr4000Frame(o)) runs.push_back({"real MESA SR4000 frame", *real, "sr4000", {}});
  const pipeline::RunConfig config;
  const bool quiet = o.quiet || o.json;
  for (DemoRun& r : runs) {
    if (!quiet) std::fprintf(stderr, "demo: %s\n", r.title.c_str());
    r.result = RunWithProgress(r.input, config, out / r.folder, quiet);
  }
  io::WriteFileAtomically(out / "index.html", IndexHtml(runs));

  CommandOutput output;
  output.json = {{"output_dir", out.string()}, {"index", (out / "index.html").string()}};
  nlohmann::json list = nlohmann::json::array();
  std::ostringstream s;
  bool ok = true;
  for (const DemoRun& r : runs) {
    ok = ok && r.result.ok();
    list.push_back({{"title", r.title}, {"input", r.input.string()}, {"report", (out / r.folder / "report.html").string()},
                    {"ok", r.result.ok()}, {"planes", r.result.Find("planes") ? r.result.Find("planes")->summary.value("plane_count", 0) : 0}});
    s << r.title << "\n" << RunSummary(r.result, ::isatty(STDOUT_FILENO) == 1) << "\n\n";
  }
  output.json["runs"] = list;
  output.json["ok"] = ok;
  s << "demo: open " << (out / "room" / "report.html").string() << " (all runs: " << (out / "index.html").string() << ")";
  output.summary = o.quiet ? std::string() : s.str();
  if (!ok) throw PartialFailure(std::move(output));
  return output;
}

}  // namespace

void RegisterDemo(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand(
      "demo", "the main job on generated data: a simulated SR-3000 room frame and sequence (and a real SR4000 frame "
              "when ../shared/data has one) through `facet run`, with reports");
  auto o = std::make_shared<DemoOptions>();
  sub->add_option("-o,--output", o->output_dir, "output folder")->capture_default_str();
  sub->add_option("--shared", o->shared_dir,
                  "folder of the real data sets (default $FACET_SHARED_DATA_DIR, else ../shared/data)");
  sub->add_option("--frames", o->frames, "frames of the simulated sequence")->capture_default_str();
  sub->add_option("--seed", o->seed, "seed of the simulation")->capture_default_str();
  sub->add_flag("--quiet", o->quiet, "no progress and no summary");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() { return RunDemo(*o); }; });
}

}  // namespace facet::cli
