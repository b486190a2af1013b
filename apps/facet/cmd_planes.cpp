// facet planes IN: plane segmentation (seed 000 region growing, seed 001 grow-largest, seed 003
// RANSAC + ICP), planes as JSON, per-point labels as PCD.
#include <chrono>
#include <memory>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/cloud_io.hpp"
#include "facet/io/label_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/pipeline/plane_stage.hpp"
#include "facet/segmentation/noise_check.hpp"

namespace facet::cli {

namespace {

struct PlanesOptions {
  std::string input;
  std::string method = "grow";
  std::optional<double> delta, epsilon, gamma;
  std::optional<std::size_t> theta;
  std::string noise = "none";
  std::uint64_t seed = 0;
  bool cells = false;
  bool local_offsets = false;
  std::string labels_out;
  std::string image_out;
  std::string planes_out;
  bool json = false;
};

// The plane stage's config from the flags: flags not given keep the Config defaults.
pipeline::PlaneStageConfig StageConfig(const PlanesOptions& o) {
  pipeline::PlaneStageConfig c;
  c.method = *pipeline::ParsePlaneMethod(o.method);  // checked by CheckOptions
  c.noise = NoiseSourceOption("planes", o.noise);
  if (o.delta) c.thresholds.delta_m = *o.delta;
  if (o.gamma) c.thresholds.gamma_m = *o.gamma;
  if (o.epsilon) {
    c.thresholds.epsilon_m2 = *o.epsilon;  // grow methods: max plane MSE [m²]
    c.ransac_icp.epsilon_m = *o.epsilon;   // ransac-icp: max point-plane distance [m]
  }
  if (o.theta) {
    c.thresholds.theta = *o.theta;
    c.ransac_icp.min_points = *o.theta;
  }
  c.grow.grow_cells = o.cells;
  c.grow.local_offsets.enabled = o.local_offsets;
  c.ransac_icp.local_offsets.enabled = o.local_offsets;
  c.seed = o.seed;
  return c;
}

void CheckOptions(const PlanesOptions& o) {
  if (!pipeline::ParsePlaneMethod(o.method))
    throw UsageError("planes: --method must be grow, grow-largest or ransac-icp, got '" + o.method + "'");
  if (o.method == "ransac-icp" && (o.delta || o.gamma))
    throw UsageError("planes: --delta and --gamma do not apply to --method ransac-icp");
  if (o.cells && o.method != "grow") throw UsageError("planes: --cells applies to --method grow only");
  if (o.local_offsets) {
    if (o.method == "grow-largest" || o.cells)
      throw UsageError("planes: --local-offsets applies to --method grow (pixels) and ransac-icp only");
    if (o.noise == "none") throw UsageError("planes: --local-offsets needs a noise model (--noise auto|tof|kinect|laser)");
  }
  NoiseSourceOption("planes", o.noise);
}

CommandOutput RunPlanes(const PlanesOptions& o) {
  CheckOptions(o);
  RequireInputFile(o.input);
  const PointCloud cloud = io::ReadCloud(o.input);
  const pipeline::PlaneStageConfig config = StageConfig(o);
  const pipeline::PlaneStageResult stage = pipeline::SegmentPlanes(cloud, config);
  const SegmentationResult& result = stage.segmentation;
  const double time_ms = stage.time_ms;
  if (!o.labels_out.empty()) {
    PointCloud labelled;
    labelled.points = cloud.points;
    labelled.width = cloud.width;
    labelled.height = cloud.height;
    labelled.labels = result.labels;
    labelled.frame_id = cloud.frame_id;
    labelled.sensor_pose = cloud.sensor_pose;
    io::WritePcd(o.labels_out, labelled);
  }
  if (!o.image_out.empty()) io::WriteLabelImage(o.image_out, cloud, result.labels);
  if (!o.planes_out.empty())
    io::WriteFileAtomically(o.planes_out, pipeline::PlanesJson(stage, true).dump(2) + "\n");
  CommandOutput out;
  out.json = pipeline::PlanesJson(stage, false);
  std::ostringstream s;
  s << o.input << ": " << result.planes.size() << " planes, " << result.unexplained_count
    << " unexplained points, " << time_ms << " ms (" << ToString(result.status) << ")";
  // A named model (tof, kinect, laser) is checked against the cloud's own noise, after the timed
  // segmentation: a model far below the sensor's noise makes the thresholds reject real surfaces.
  if (stage.noise && config.noise != pipeline::NoiseSource::kAuto) {
    const NoiseModelCheck check = CheckNoiseModel(cloud, *stage.noise);
    if (check.valid) {
      out.json["noise_check"] = {{"ratio", check.ratio},
                                 {"range_m", check.range_m},
                                 {"cloud_sigma_m", check.cloud_sigma_m},
                                 {"model_sigma_m", check.model_sigma_m},
                                 {"underestimates", check.underestimates}};
      if (check.underestimates)
        s << "\n  warning: the " << o.noise << " noise model underestimates this cloud's noise: σ " << check.cloud_sigma_m << " m estimated at " << check.range_m
          << " m against the model's " << check.model_sigma_m << " m (" << check.ratio
          << "×); try --noise auto";
    }
  }
  for (std::size_t k = 0; k < result.planes.size(); ++k) {
    const SegmentedPlane& p = result.planes[k];
    s << "\n  " << k + 1 << ": n = (" << p.plane.normal.x() << ", " << p.plane.normal.y() << ", "
      << p.plane.normal.z() << "), d = " << p.plane.d << " m, " << p.point_count << " points, rms "
      << std::sqrt(p.mse) << " m";
  }
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterPlanes(CLI::App& app, Action& action) {
  CLI::App* sub =
      app.add_subcommand("planes", "plane segmentation: planes (JSON) and per-point labels (PCD)");
  auto o = std::make_shared<PlanesOptions>();
  sub->add_option("IN", o->input, "point file (any format facet reads)")->required();
  sub->add_option("--method", o->method, "grow (seed 000), grow-largest (seed 001) or ransac-icp (seed 003)");
  const GrowThresholds grow;
  const RansacIcpConfig ransac;
  sub->add_option("--delta", o->delta, "δ [m]: max neighbour distance (grow methods; default " +
                                           Number(grow.delta_m) + ")");
  sub->add_option("--epsilon", o->epsilon,
                  "ε: max plane MSE [m²] for grow methods (default " + Number(grow.epsilon_m2) +
                      "), max point-plane distance [m] for ransac-icp (default " + Number(ransac.epsilon_m) +
                      "); fixed thresholds only");
  sub->add_option("--gamma", o->gamma, "γ [m]: max point-plane distance (grow methods; default " +
                                           Number(grow.gamma_m) + "); fixed thresholds only");
  sub->add_option("--theta", o->theta, "θ [points]: planes need more points (default " +
                                           std::to_string(grow.theta) + "; ransac-icp " +
                                           std::to_string(ransac.min_points) + ")");
  sub->add_option("--noise", o->noise,
                  "thresholds from the range noise σ(r) instead of ε and γ: auto (estimated from IN), tof, "
                  "kinect, laser, or none for the fixed ε and γ (default " + o->noise + ")");
  sub->add_flag("--cells", o->cells,
                "--method grow: grow over cells of the range image, the fast path (organized input; "
                "docs/planes.md)");
  sub->add_flag("--local-offsets", o->local_offsets,
                "noise-aware mode, organized input: release and regrow pixels whose local mean residual is "
                "off their plane beyond the noise (e.g. a table's edge faces taken by its top; off by "
                "default, up to 2x the time; docs/planes.md, \"Table faces, session 17\")");
  sub->add_option("--seed", o->seed, "random seed (results are deterministic for a seed)");
  sub->add_option("--labels-out", o->labels_out,
                  "write x y z label (uint32, 0 = unexplained) as PCD, same layout as IN");
  sub->add_option("--image-out", o->image_out,
                  "write a PNG picture of the planes (organized: the image; unorganized: a panorama)");
  sub->add_option("-o,--output", o->planes_out, "write the planes (with centroid and covariance) as JSON");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() { return RunPlanes(*o); }; });
}

}  // namespace facet::cli
