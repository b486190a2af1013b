// facet model IN: plane segmentation, then outlines, triangles and the model's statistics.
#include <map>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "facet/core/intrinsics_estimation.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/io/label_image.hpp"
#include "facet/io/ply.hpp"
#include "facet/pipeline/polygon_stage.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/model_io.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "model_map.hpp"

namespace facet::cli {
namespace {

struct ModelOptions {
  std::string input, output, polygons_path, image_path;
  std::string outline = "concave";
  std::string surface = "polygons";
  double simplify_px = polygon::OutlineConfig{}.simplify_pixels;
  bool simplify_given = false;  // --simplify-px: a fixed τ instead of the sensor model's
  std::string noise = "none";   // --noise: as facet planes
  double merge_cell_m = polygon::MapMergeConfig{}.cell_m;
  int threads = polygon::OutlineConfig{}.threads;  // --threads: outlines and triangulation
  bool merge = false;
  bool json = false;
};

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void WriteMesh(const std::string& path, const TriangleMesh& mesh) {
  const std::string ext = Extension(path);
  if (ext == ".ply")
    io::WritePly(path, mesh);
  else if (ext == ".obj")
    polygon::WriteObj(path, mesh);
  else
    throw UsageError(path + ": the mesh is written as .ply or .obj");
}

pipeline::PolygonStageConfig ModelStageConfig(const ModelOptions& o) {
  pipeline::PolygonStageConfig config;
  config.merge = o.merge;
  config.outline.method = o.outline == "convex" ? polygon::OutlineMethod::kConvex : polygon::OutlineMethod::kConcave;
  config.outline.simplify_pixels = o.simplify_px;
  if (o.simplify_given) config.outline.noise_tolerance = false;
  config.mesh.surface = o.surface == "quadtree" ? polygon::SurfaceKind::kQuadtree : polygon::SurfaceKind::kPolygons;
  config.outline.threads = o.threads;
  config.mesh.threads = o.threads;
  return config;
}

CommandOutput RunModel(const ModelOptions& o) {
  const pipeline::NoiseSource noise = NoiseSourceOption("model", o.noise);
  if (Extension(o.output) != ".ply" && Extension(o.output) != ".obj")
    throw UsageError(o.output + ": the mesh is written as .ply or .obj");
  std::error_code ec;
  if (std::filesystem::is_directory(o.input, ec)) {  // a map: frames and poses.txt
    if (!o.merge) throw UsageError(o.input + ": a folder of frames is modelled with --merge (polygons merged across frames)");
    if (!o.image_path.empty()) throw UsageError("model: --image-out needs one frame, not a folder");
    MapModelOptions map{o.input, o.output, o.polygons_path, ModelStageConfig(o), {}, noise};
    map.merge.cell_m = o.merge_cell_m;
    return RunMapModel(map);
  }
  RequireInputFile(o.input);
  const PointCloud cloud = io::ReadCloud(o.input);
  std::optional<CameraIntrinsics> camera;  // the view of --image-out
  if (!o.image_path.empty()) {
    camera = cloud.intrinsics;
    if (!camera)
      if (const auto estimate = EstimatePinholeIntrinsics(cloud, {.max_rms_px = 2.0, .min_points = 100}))
        camera = estimate->intrinsics;  // a picture: a pixel or two of lens distortion is fine
    if (!camera) throw UsageError("model: --image-out needs a camera: " + o.input + " is not an organized pinhole image");
  }
  const auto start = std::chrono::steady_clock::now();
  pipeline::PolygonStageConfig stage = ModelStageConfig(o);
  const SegmentationResult seg = SegmentForModel(cloud, noise, stage);
  const double segmentation_ms = MillisecondsSince(start);
  const pipeline::PolygonStageResult model = pipeline::BuildPolygonModel(cloud, seg, stage);
  const double polygon_ms = model.time_ms;
  const double time_ms = segmentation_ms + polygon_ms;
  const polygon::ModelStatistics& s = model.statistics;
  WriteMesh(o.output, model.mesh);
  if (!o.polygons_path.empty()) polygon::WritePolygonsJson(o.polygons_path, model.polygons);
  if (camera) io::WriteFileAtomically(o.image_path, io::EncodePngRgb(io::RenderMeshLabels(model.mesh, *camera)));

  CommandOutput out;
  out.json = pipeline::ModelJson(model);
  out.json.update({{"input", o.input},
                   {"output", o.output},
                   {"outline", o.outline},
                   {"surface", o.surface},
                   {"noise", o.noise},
                   {"segmentation_status", ToString(seg.status)},
                   {"planes", model.planes.size()},
                   {"segmentation_ms", segmentation_ms},
                   {"polygon_ms", polygon_ms},
                   {"time_ms", time_ms}});
  if (!o.polygons_path.empty()) out.json["polygons_file"] = o.polygons_path;
  std::ostringstream m;
  m << o.input << ": " << model.planes.size() << " planes (" << ToString(seg.status) << ")";
  if (o.merge) m << ", " << model.merges << " merged";
  m << " -> " << s.polygons << " polygons, " << s.vertices << " vertices, " << s.triangles << " triangles\n"
    << "  compression rate " << s.compression_rate << " (1 - 3*triangles/" << s.input_points << " points), rms "
    << s.rms_distance_m * 1000.0 << " mm, max " << s.max_distance_m * 1000.0 << " mm over " << s.modelled_points
    << " points\n";
  if (const std::string line = pipeline::ReductionSummary(model.reduction); !line.empty()) m << "  " << line << "\n";
  m << "  " << time_ms << " ms (segmentation " << segmentation_ms << " ms), wrote " << o.output;
  if (!o.polygons_path.empty()) m << " and " << o.polygons_path;
  out.summary = m.str();
  return out;
}

}  // namespace

void RegisterModel(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("model", "plane segmentation, then polygons: a compact labelled mesh model");
  auto o = std::make_shared<ModelOptions>();
  sub->add_option("IN", o->input, "point file, or with --merge a folder of frames (.pcd/.ply) and poses.txt")->required();
  sub->add_option("-o,--output", o->output, "model mesh (.ply with per-face colour and plane id, or .obj)")->required();
  sub->add_option("--outline", o->outline, "concave (default: outlines with holes) or convex (seed 000: Graham scan)")
      ->check(CLI::IsMember({"concave", "convex"}));
  sub->add_option("--surface", o->surface, "polygons (default: triangulated outlines) or quadtree (seed 003)")
      ->check(CLI::IsMember({"polygons", "quadtree"}));
  sub->add_option("--simplify-px", o->simplify_px,
                  "fixed Douglas-Peucker tolerance of the outlines [px or grid cells] (default: traced outlines from "
                  "the sensor noise model, at least " + Number(polygon::OutlineConfig{}.footprint_pixels) +
                      " px; grid outlines " + Number(o->simplify_px) + " cells)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--noise", o->noise,
                  "segmentation thresholds and outline tolerance from the range noise σ(r): auto (estimated "
                  "from IN), tof, kinect, laser; none: the paper's fixed ε and γ, outlines with the ToF model "
                  "(default none; as facet planes --noise)");
  sub->add_flag("--merge", o->merge,
                "merge neighbouring coplanar regions first (seed 001 §3.2; organized input); on a folder, also "
                "merge the frames' coplanar, touching or overlapping polygons in the world frame of poses.txt");
  sub->add_option("--merge-cell", o->merge_cell_m,
                  "folder: raster cell of the merged polygons' union [m] (default " + Number(o->merge_cell_m) + ")")
      ->check(CLI::PositiveNumber);
  sub->add_option("--threads", o->threads,
                  "threads for the outlines and triangles (1: serial, 0: all cores; default " +
                      std::to_string(o->threads) + "; the model is the same for every value)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--polygons", o->polygons_path, "also write the polygons as JSON");
  sub->add_option("--image-out", o->image_path,
                  "also write a PNG of the model seen by the input's camera (organized input)");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o, sub] {
    o->simplify_given = sub->count("--simplify-px") > 0;
    action = [o]() { return RunModel(*o); };
  });
}

}  // namespace facet::cli
