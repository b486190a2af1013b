// facet model DIR --merge (model_map.hpp).
#include "model_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "facet/io/cloud_io.hpp"
#include "facet/io/ply.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/model_io.hpp"
#include "facet/polygon/reduction.hpp"
#include "facet/segmentation/region_growing.hpp"

namespace facet::cli {
namespace {

std::vector<std::filesystem::path> MapFrameFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (entry.is_regular_file() && (ext == ".pcd" || ext == ".ply")) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

SegmentationResult SegmentForModel(const PointCloud& cloud, pipeline::NoiseSource noise,
                                   pipeline::PolygonStageConfig& stage) {
  pipeline::PlaneStageConfig planes;
  planes.noise = noise;
  pipeline::PlaneStageResult r = pipeline::SegmentPlanes(cloud, planes);
  if (r.noise) stage.outline.noise = *r.noise;
  return std::move(r.segmentation);
}

CommandOutput RunMapModel(const MapModelOptions& o) {
  const std::filesystem::path dir(o.dir);
  const std::vector<std::filesystem::path> files = MapFrameFiles(dir);
  if (files.empty()) throw UsageError(o.dir + ": no .pcd or .ply frames in the folder");
  const std::filesystem::path poses_file = dir / "poses.txt";
  if (!std::filesystem::exists(poses_file))
    throw UsageError(poses_file.string() + ": missing (one 't tx ty tz qx qy qz qw' pose per frame)");
  const std::vector<io::StampedPose> poses = io::ReadTumTrajectory(poses_file);
  if (poses.size() != files.size())
    throw UsageError(poses_file.string() + ": " + std::to_string(poses.size()) + " poses for " +
                     std::to_string(files.size()) + " frames");
  const auto start = std::chrono::steady_clock::now();
  std::vector<polygon::FramePolygons> frames;
  std::vector<Eigen::Vector3d> modelled;  // every frame's labelled points, in the world frame
  std::size_t input_points = 0;
  std::vector<polygon::MeshReduction> frame_reductions;  // each frame's raw mesh against its own planes
  double frame_polygon_ms = 0.0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const PointCloud cloud = io::ReadCloud(files[i]);
    pipeline::PolygonStageConfig stage = o.stage;
    const SegmentationResult seg = SegmentForModel(cloud, o.noise, stage);
    const pipeline::PolygonStageResult model = pipeline::BuildPolygonModel(cloud, seg, stage);
    frame_polygon_ms += model.time_ms;
    input_points += model.statistics.input_points;
    frame_reductions.push_back(model.reduction);
    for (std::size_t k = 0; k < cloud.size(); ++k)
      if (model.labels[k] != 0 && cloud.IsValid(k)) modelled.push_back(poses[i].pose * cloud.points[k].cast<double>());
    frames.push_back({poses[i].pose, model.polygons});
  }
  const auto merge_start = std::chrono::steady_clock::now();
  const polygon::MapMergeResult merged = polygon::MergeMapPolygons(frames, o.merge);
  const TriangleMesh mesh = polygon::BuildModelMesh(merged.polygons, o.stage.mesh);
  const double merge_ms = MillisecondsSince(merge_start);
  const double time_ms = MillisecondsSince(start);
  // Point-to-model distances of the frames' plane points to the merged mesh.
  const std::vector<double> d = mesh.triangles.empty() ? std::vector<double>{} : polygon::DistancesToMesh(modelled, mesh);
  double sq = 0.0, worst = 0.0;
  for (const double x : d) {
    sq += x * x;
    worst = std::max(worst, x);
  }
  const double rms = d.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(d.size()));
  std::size_t vertices = 0;
  for (const polygon::PlanarPolygon& p : merged.polygons) vertices += polygon::VertexCount(p.polygon);
  // Seed 001 counts the raw triangles of every frame against the merged model's polygons.
  const polygon::MeshReduction reduction = polygon::CombineMeshReductions(frame_reductions, merged.polygons.size());
  const double compression =
      input_points == 0 ? 0.0 : 1.0 - 3.0 * static_cast<double>(mesh.triangles.size()) / static_cast<double>(input_points);
  const std::string ext = std::filesystem::path(o.output).extension().string();
  if (ext == ".obj")
    polygon::WriteObj(o.output, mesh);
  else
    io::WritePly(o.output, mesh);
  if (!o.polygons_path.empty()) polygon::WritePolygonsJson(o.polygons_path, merged.polygons);

  CommandOutput out;
  out.json = {{"input", o.dir},
              {"output", o.output},
              {"frames", files.size()},
              {"merge_status", polygon::ToString(merged.status)},
              {"input_polygons", merged.input_polygons},
              {"groups", merged.groups},
              {"merged_groups", merged.merged_groups},
              {"polygons", merged.polygons.size()},
              {"vertices", vertices},
              {"triangles", mesh.triangles.size()},
              {"input_points", input_points},
              {"modelled_points", d.size()},
              {"compression_rate", compression},
              {"rms_error_m", rms},
              {"max_error_m", worst},
              {"frame_polygon_ms", frame_polygon_ms},
              {"merge_ms", merge_ms},
              {"time_ms", time_ms}};
  out.json.update(pipeline::ReductionJson(reduction));
  if (!o.polygons_path.empty()) out.json["polygons_file"] = o.polygons_path;
  std::ostringstream m;
  m << o.dir << ": " << files.size() << " frames, " << merged.input_polygons << " polygons -> " << merged.polygons.size()
    << " merged polygons (" << merged.merged_groups << " groups of several), " << vertices << " vertices, "
    << mesh.triangles.size() << " triangles\n  compression rate " << compression << ", rms " << rms * 1000.0
    << " mm over " << d.size() << " points\n  ";
  if (const std::string line = pipeline::ReductionSummary(reduction); !line.empty()) m << line << "\n  ";
  m << time_ms << " ms (merge " << merge_ms << " ms), wrote " << o.output;
  if (!o.polygons_path.empty()) m << " and " << o.polygons_path;
  out.summary = m.str();
  return out;
}

}  // namespace facet::cli
