// facet map3d: 3D from a moving robot (seed 001 §2.3): the horizontal laser's poses (scan
// matching + loop closure), the upward laser's scans placed with them, and the compact model
// of that sweep through the polygon stage (as facet model does).
#include <chrono>
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/carmen.hpp"
#include "facet/io/ply.hpp"
#include "facet/pipeline/polygon_stage.hpp"
#include "facet/polygon/reduction.hpp"
#include "facet/scanmatch/estimate.hpp"
#include "facet/scanmatch/log_scans.hpp"
#include "facet/scanmatch/sweep3d.hpp"
#include "facet/segmentation/grow_largest.hpp"

namespace facet::cli {
namespace {

struct Map3dOptions {
  std::string input, up, output, raw_mesh, odometry = "log";
  bool no_loop_closure = false, json = false;
  scanmatch::SweepConfig sweep;
};

/// The horizontal log and the upward laser's log of LOG|DIR (DIR: scans.log and up.log).
std::pair<std::string, std::string> InputLogs(const Map3dOptions& o) {
  if (std::filesystem::is_directory(o.input)) {
    const std::filesystem::path dir(o.input);
    return {(dir / "scans.log").string(), o.up.empty() ? (dir / "up.log").string() : o.up};
  }
  if (o.up.empty())
    throw UsageError("map3d: " + o.input + " is a log without a second laser stream; give --up UP.log (or a folder "
                     "with scans.log and up.log, as facet simulate --sensor laser2d --up-laser writes)");
  return {o.input, o.up};
}

// Seed 001's own plane search for its own data (§3.1): random seed points, the largest region
// of each round kept, δ = 0.3 m and γ = 0.1 m (the paper's values; its ε = 2.8 has no stated unit,
// seed 000's 0.001 m² is kept). The candidates are the 16 nearest within δ, which reach the
// neighbouring scans. With seed 000's δ = 0.1 m, γ = 0.05 m and 8 neighbours (the unorganized
// default) every region stayed inside one scan: a scan's points lie exactly in the laser's scan
// plane, its own beams are the nearest candidates, and the next scan (5–10 cm on) was then off
// that "plane" (docs/scanmatch.md: 133 strip regions for a corridor, against 5 now).
GrowLargestConfig SweepSegmentation() {
  GrowLargestConfig c;
  c.thresholds.delta_m = 0.3;
  c.thresholds.gamma_m = 0.1;
  c.max_neighbors = 16;
  return c;
}

CommandOutput RunMap3d(const Map3dOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.odometry != "log" && o.odometry != "none")
    throw UsageError("map3d: --odometry must be log or none, got '" + o.odometry + "'");
  const std::string ext = std::filesystem::path(o.output).extension().string();
  if (ext != ".ply") throw UsageError("map3d: " + o.output + ": the model is written as .ply");
  const auto [log_path, up_path] = InputLogs(o);
  RequireInputFile(log_path);
  RequireInputFile(up_path);
  const scanmatch::LogScans scans = scanmatch::PrepareLogScans(io::ReadCarmenLog(log_path));
  if (scans.scans.empty()) throw UsageError(log_path + ": no laser scans");
  const io::CarmenLog up = io::ReadCarmenLog(up_path);
  if (up.scans.empty()) throw UsageError(up_path + ": no laser scans");
  const std::vector<Pose2> prior = o.odometry == "log" ? scans.odometry : std::vector<Pose2>{};
  const scanmatch::EstimateResult estimate = scanmatch::EstimatePoses(
      scans.scans, prior, scans.robot_poses.front(), {}, {}, !o.no_loop_closure);
  const double poses_ms = MillisecondsSince(start);
  const scanmatch::SweepCloud sweep = scanmatch::PlaceSweep(up.scans, scans.times_s, estimate.poses, o.sweep);
  if (sweep.cloud.CountValid() == 0)
    throw UsageError(up_path + ": no upward scan could be placed (time stamps outside the log's, or no returns)");
  std::vector<std::string> files;
  const TriangleMesh raw = scanmatch::MeshSweep(sweep, o.sweep);  // also seed 001's reduction below
  if (!o.raw_mesh.empty()) {
    io::WritePly(o.raw_mesh, raw);
    files.push_back(o.raw_mesh);
  }
  // The sweep is organized by scan and beam, not a camera image: the model is built from its
  // valid points as an unorganized cloud (the polygon stage's image-grid outlines need a camera).
  std::vector<std::size_t> valid;
  for (std::size_t i = 0; i < sweep.cloud.size(); ++i)
    if (sweep.cloud.IsValid(i)) valid.push_back(i);
  const PointCloud points = sweep.cloud.Select(valid);
  const SegmentationResult seg = GrowLargestPlanes(points, SweepSegmentation());
  const pipeline::PolygonStageResult model = pipeline::BuildPolygonModel(points, seg, {});
  // The raw mesh's vertices are the sweep's valid points in index order, i.e. `points`.
  const polygon::MeshReduction reduction = polygon::ComputeMeshReduction(raw, model.labels, model.polygons);
  io::WritePly(o.output, model.mesh);
  files.insert(files.begin(), o.output);
  CommandOutput out;
  out.json = pipeline::ModelJson(model);
  out.json.update({{"log", log_path},
                   {"up_log", up_path},
                   {"scans", scans.scans.size()},
                   {"up_scans", up.scans.size()},
                   {"sweep_rows", sweep.cloud.height},
                   {"sweep_points", sweep.cloud.CountValid()},
                   {"dropped_time", sweep.dropped_time},
                   {"dropped_shape", sweep.dropped_shape},
                   {"dropped_readings", sweep.dropped_readings},
                   {"loop_closure", estimate.loop_closure},
                   {"loop_closures", estimate.loops.closures.size()},
                   {"planes", model.planes.size()},
                   {"segmentation_status", ToString(seg.status)},
                   {"poses_ms", poses_ms},
                   {"files", files},
                   {"time_ms", MillisecondsSince(start)}});
  out.json.update(pipeline::ReductionJson(reduction));
  std::ostringstream s;
  s << "map3d " << o.input << ": " << scans.scans.size() << " poses, " << sweep.cloud.height << " upward scans ("
    << sweep.cloud.CountValid() << " points) -> " << model.planes.size() << " planes, "
    << model.statistics.polygons << " polygons, " << model.statistics.triangles << " triangles -> " << o.output;
  if (const std::string line = pipeline::ReductionSummary(reduction); !line.empty()) s << "\n  " << line;
  if (sweep.dropped_time + sweep.dropped_shape > 0)
    s << "\n  warning: " << sweep.dropped_time + sweep.dropped_shape
      << " upward scan(s) dropped (outside the poses' time span or another beam count)";
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterMap3d(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("map3d", "3D model from a moving robot's upward laser (seed 001 §2.3)");
  auto o = std::make_shared<Map3dOptions>();
  const scanmatch::SweepConfig d;
  sub->add_option("input", o->input, "horizontal CARMEN log, or a folder with scans.log and up.log")->required();
  sub->add_option("-o,--output", o->output, "compact model mesh (.ply)")->required();
  sub->add_option("--up", o->up, "the upward laser's CARMEN log (default: up.log in the folder)");
  sub->add_option("--raw-mesh", o->raw_mesh, "also the raw sweep mesh (.ply): consecutive points joined when close");
  sub->add_option("--odometry", o->odometry, "motion prior of the matching: log | none (default log)");
  sub->add_option("--max-edge", o->sweep.max_edge_m,
                  "raw mesh: absolute part of the longest edge [m] (default " + Number(d.max_edge_m) + ")");
  sub->add_flag("--no-loop-closure", o->no_loop_closure, "incremental poses only");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() -> CommandOutput { return RunMap3d(*o); }; });
}

}  // namespace facet::cli
