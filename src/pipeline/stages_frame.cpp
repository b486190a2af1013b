// The stages on one cloud: input, planes, evaluation, polygons.
#include <algorithm>
#include <cmath>
#include <map>

#include "facet/core/error.hpp"
#include "facet/core/intrinsics_estimation.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/io/label_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/io/ply.hpp"
#include "facet/polygon/model_io.hpp"
#include "run_context.hpp"
#include "top_view.hpp"

namespace facet::pipeline::detail {
namespace {

std::optional<std::vector<std::uint32_t>> TruthOf(const PointCloud& cloud, const std::string& field) {
  if (field == "label" && cloud.HasLabels()) return cloud.labels;
  const ExtraField* f = cloud.FindExtra(field);
  if (f == nullptr || f->count != 1 || f->values.size() != cloud.size()) return std::nullopt;
  std::vector<std::uint32_t> labels(cloud.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double v = f->values[i];
    labels[i] = std::isfinite(v) && v > 0.0 && v < 4.0e9 ? static_cast<std::uint32_t>(v) : 0u;
  }
  return labels;
}

bool IsCloudFile(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const std::vector<std::string> kExt{".pcd", ".ply", ".xyz", ".csv", ".txt", ".bin", ".dat", ".png", ".tif", ".tiff"};
  return std::find(kExt.begin(), kExt.end(), ext) != kExt.end() && p.filename() != "poses.txt";
}

nlohmann::json CloudSummary(const PointCloud& cloud) {
  return {{"points", cloud.size()},
          {"valid_points", cloud.CountValid()},
          {"organized", cloud.organized()},
          {"width", cloud.width},
          {"height", cloud.height},
          {"fields", cloud.FieldNames()},
          {"intrinsics", cloud.intrinsics.has_value()}};
}

}  // namespace

void WriteOutput(const RunContext& ctx, StageReport& report, const std::string& file, const std::string& bytes) {
  io::WriteFileAtomically(ctx.out / file, bytes);
  report.outputs.push_back(file);
}

void RunInputStage(RunContext& ctx, StageReport& report) {
  const std::string& truth_field = ctx.config->evaluation.truth_field;
  if (!ctx.sequence) {
    ctx.cloud = io::ReadCloud(ctx.input);
    if (ctx.cloud.CountValid() == 0)
      throw FormatError::InFile(ctx.input.string(), ctx.cloud.empty() ? "no points" : "no valid (finite) points");
    ctx.camera = ctx.cloud.intrinsics;
    if (!ctx.camera && ctx.cloud.organized())  // a range image written without its camera (PCD)
      if (const auto estimate = EstimatePinholeIntrinsics(ctx.cloud, {.max_rms_px = 2.0, .min_points = 100}))
        ctx.camera = estimate->intrinsics;  // for pictures: a pixel or two of lens distortion is fine
    ctx.camera_frames = ctx.camera.has_value();
    ctx.truth = TruthOf(ctx.cloud, truth_field);
    report.summary = CloudSummary(ctx.cloud);
    report.summary["file"] = ctx.input.string();
    report.summary["camera"] = ctx.camera.has_value();
    report.summary["ground_truth_field"] = ctx.truth ? nlohmann::json(truth_field) : nlohmann::json(nullptr);
    return;
  }
  for (const auto& entry : std::filesystem::directory_iterator(ctx.input))
    if (entry.is_regular_file() && IsCloudFile(entry.path())) ctx.frames.push_back(entry.path());
  std::sort(ctx.frames.begin(), ctx.frames.end());
  if (ctx.frames.size() < 2)
    throw FormatError::InFile(ctx.input.string(), "a sequence needs at least 2 frames, found " +
                                                      std::to_string(ctx.frames.size()));
  if (ctx.frames.size() > ctx.config->sequence.max_frames)
    throw FormatError::InFile(ctx.input.string(), std::to_string(ctx.frames.size()) +
                                                      " frames, above sequence.max_frames = " +
                                                      std::to_string(ctx.config->sequence.max_frames));
  std::size_t points = 0, valid = 0;
  for (std::size_t i = 0; i < ctx.frames.size(); ++i) {
    ctx.frame_clouds.push_back(io::ReadCloud(ctx.frames[i]));
    if (ctx.frame_clouds.back().CountValid() == 0)
      throw FormatError::InFile(ctx.frames[i].string(), "no valid (finite) points");
    points += ctx.frame_clouds.back().size();
    valid += ctx.frame_clouds.back().CountValid();
    if (*ctx.progress) (*ctx.progress)("input", i + 1, ctx.frames.size());
  }
  const PointCloud& first = ctx.frame_clouds.front();
  ctx.camera_frames = first.intrinsics.has_value() ||
                      (first.organized() && EstimatePinholeIntrinsics(first, {.max_rms_px = 2.0, .min_points = 100}));
  report.summary = {{"folder", ctx.input.string()}, {"frames", ctx.frames.size()}, {"points", points},
                    {"valid_points", valid}, {"first_frame", CloudSummary(ctx.frame_clouds.front())}};
}

void RunPlaneStage(RunContext& ctx, StageReport& report) {
  ctx.planes = SegmentPlanes(ctx.cloud, ctx.config->planes);
  const SegmentationResult& seg = ctx.planes->segmentation;
  WriteOutput(ctx, report, "planes.json", PlanesJson(*ctx.planes, true).dump(2) + "\n");
  PointCloud labelled;
  labelled.points = ctx.cloud.points;
  labelled.width = ctx.cloud.width;
  labelled.height = ctx.cloud.height;
  labelled.labels = seg.labels;
  labelled.frame_id = ctx.cloud.frame_id;
  labelled.sensor_pose = ctx.cloud.sensor_pose;
  WriteOutput(ctx, report, "labels.pcd", io::EncodePcd(labelled));
  if (ctx.sequence) {  // a map: seen from above
    const Eigen::Vector3d up = ctx.camera_frames ? Eigen::Vector3d(0, -1, 0) : Eigen::Vector3d(0, 0, 1);
    const std::string png = io::EncodePngRgb(RenderTopView(ctx.cloud, seg.labels, up, {.min_pixel_m = 2.0 * ctx.config->sequence.map_voxel_m}));
    WriteOutput(ctx, report, "planes.png", png);
    ctx.images.push_back({"the map seen from above (a floor-plan cut at 85 % of its height), coloured by plane", "planes.png", png});
  } else {
    const std::string png = io::EncodePngRgb(io::RenderLabels(ctx.cloud, seg.labels));
    WriteOutput(ctx, report, "planes.png", png);
    ctx.images.push_back({ctx.cloud.organized() ? "range image coloured by plane" : "panorama coloured by plane",
                          "planes.png", png});
  }
  report.summary = PlanesJson(*ctx.planes, false);
  report.summary["method"] = ToString(ctx.config->planes.method);
  report.summary["plane_count"] = seg.planes.size();
  if (seg.planes.empty()) report.message = "no plane found (" + ToString(seg.status) + ")";
}

void RunEvaluationStage(RunContext& ctx, StageReport& report) {
  if (!ctx.truth) {
    report.status = StageStatus::kSkipped;
    report.message = "the input has no ground-truth field '" + ctx.config->evaluation.truth_field + "'";
    return;
  }
  evaluation::SegCompConfig c;
  c.tolerance = ctx.config->evaluation.tolerance;
  ctx.segcomp = evaluation::CompareSegmentations(ctx.planes->segmentation.labels, *ctx.truth,
                                                 ctx.cloud.organized() ? &ctx.cloud : nullptr, c);
  const evaluation::SegCompResult& r = *ctx.segcomp;
  report.summary = {{"tolerance", r.tolerance},
                    {"truth_regions", r.truth_regions},
                    {"machine_regions", r.machine_regions},
                    {"correct", r.correct},
                    {"over_segmented", r.over_segmented},
                    {"under_segmented", r.under_segmented},
                    {"missed", r.missed},
                    {"noise", r.noise},
                    {"angle_error_mean_deg", r.angle_error_mean_deg ? nlohmann::json(*r.angle_error_mean_deg)
                                                                     : nlohmann::json(nullptr)}};
}

void RunPolygonStage(RunContext& ctx, StageReport& report) {
  PolygonStageConfig polygons = ctx.config->polygons;
  if (ctx.planes->noise) polygons.outline.noise = *ctx.planes->noise;  // the outlines' τ: the planes' σ(r)
  ctx.model = BuildPolygonModel(ctx.cloud, ctx.planes->segmentation, polygons);
  const TriangleMesh& mesh = ctx.model->mesh;
  WriteOutput(ctx, report, "model.ply", io::EncodePly(mesh));
  WriteOutput(ctx, report, "polygons.json", polygon::EncodePolygonsJson(ctx.model->polygons));
  if (ctx.camera && !mesh.triangles.empty()) {
    const std::string png = io::EncodePngRgb(io::RenderMeshLabels(mesh, *ctx.camera));
    WriteOutput(ctx, report, "model.png", png);
    ctx.images.push_back({"polygon model seen by the camera", "model.png", png});
  }
  report.summary = ModelJson(*ctx.model);
  report.summary["time_ms"] = ctx.model->time_ms;
}

}  // namespace facet::pipeline::detail
