// facet classify train | apply: terrain classes (vegetation, surface, linear) by seed 002.
#include <sstream>

#include "cli_common.hpp"
#include "facet/classify/classifier.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/classify/model_io.hpp"
#include "facet/classify/noise_constants.hpp"
#include "facet/io/cloud_io.hpp"

namespace facet::cli {
namespace {

struct TrainArgs {
  std::vector<std::string> clouds;
  std::string labels_field = "label", label_map, output, scale = "adaptive", normalization = "sum";
  classify::TrainConfig config;
  std::string neighborhoods = classify::ToString(config.spec.neighborhoods);
  bool json = false;  // read by main.cpp through the option
};

nlohmann::json ClassCounts(const std::size_t counts[4]) {
  nlohmann::json j = nlohmann::json::object();
  for (std::uint32_t c = 0; c <= classify::kClassCount; ++c)
    j[c == 0 ? "unclassified" : classify::ClassName(c)] = counts[c];
  return j;
}

CommandOutput RunTrain(TrainArgs a) {
  const auto start = std::chrono::steady_clock::now();
  if (!a.label_map.empty()) RequireInputFile(a.label_map);
  const classify::LabelMap map =
      a.label_map.empty() ? classify::IdentityLabelMap() : classify::ReadLabelMap(a.label_map);
  a.config.spec.method = classify::ParseScaleMethod(a.scale);
  a.config.spec.normalization = classify::ParseFeatureNormalization(a.normalization);
  a.config.spec.neighborhoods = classify::ParseNeighborhoodMode(a.neighborhoods);
  classify::Validate(a.config);
  std::vector<PointCloud> clouds;
  std::vector<classify::LabelledCloud> labelled;
  clouds.reserve(a.clouds.size());
  for (const std::string& path : a.clouds) {
    RequireInputFile(path);
    clouds.push_back(io::ReadCloud(path));
    try {
      labelled.push_back(
          {&clouds.back(), classify::MapLabels(classify::IntegerField(clouds.back(), a.labels_field), map)});
    } catch (const std::invalid_argument& e) {
      throw UsageError(path + ": " + e.what());
    }
  }
  const classify::TrainResult r = classify::TrainClassifier(labelled, a.config);
  classify::SaveModel(a.output, r.model);
  CommandOutput out;
  out.json = {{"model", a.output},
              {"scale", a.scale},
              {"neighborhoods", a.neighborhoods},
              {"samples", ClassCounts(r.samples)},
              {"degenerate", r.degenerate},
              {"missing_classes", r.missing_classes},
              {"time_ms", MillisecondsSince(start)}};
  out.json["samples"].erase("unclassified");
  std::ostringstream s;
  s << "trained a " << a.scale << "-scale classifier on " << a.clouds.size() << " cloud(s): " << r.samples[1]
    << " vegetation, " << r.samples[2] << " surface, " << r.samples[3] << " linear samples -> " << a.output;
  for (std::uint32_t c : r.missing_classes)
    s << "\n  warning: too few " << classify::ClassName(c) << " samples";
  out.summary = s.str();
  return out;
}

struct ApplyArgs {
  std::string input, model, output;
  bool json = false;  // read by main.cpp through the option
};

CommandOutput RunApply(const ApplyArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  RequireInputFile(a.input);
  RequireInputFile(a.model);
  const classify::ClassifierModel model = classify::LoadModel(a.model);
  PointCloud cloud = io::ReadCloud(a.input);
  const classify::ClassificationResult r = classify::ClassifyCloud(cloud, model);
  // Add every field first: AddExtra may move the earlier ones.
  cloud.AddExtra("class", FieldType::kUInt32);
  cloud.AddExtra("confidence", FieldType::kFloat32);
  cloud.AddExtra("support_radius", FieldType::kFloat32);
  ExtraField& cls = *cloud.FindExtra("class");
  ExtraField& conf = *cloud.FindExtra("confidence");
  ExtraField& radius = *cloud.FindExtra("support_radius");
  cloud.normals.resize(cloud.size());
  std::size_t status[6] = {};
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cls.values[i] = r.classes[i];
    conf.values[i] = r.confidence[i];
    radius.values[i] = r.scales[i].radius_m;
    cloud.normals[i] = r.scales[i].normal;
    ++status[static_cast<std::size_t>(r.scales[i].status)];
  }
  io::WriteCloud(a.output, cloud);
  CommandOutput out;
  out.json = {{"output", a.output},
              {"points", cloud.size()},
              {"classes", ClassCounts(r.counts)},
              {"time_ms", MillisecondsSince(start)}};
  for (std::uint8_t s = 0; s < 6; ++s)
    out.json["scale_status"][classify::ToString(static_cast<classify::ScaleStatus>(s))] = status[s];
  std::ostringstream s;
  s << cloud.size() << " points: " << r.counts[1] << " vegetation, " << r.counts[2] << " surface, "
    << r.counts[3] << " linear, " << r.counts[0] << " unclassified -> " << a.output;
  out.summary = s.str();
  return out;
}

struct CalibrateArgs {
  std::vector<std::string> clouds;
  classify::NoiseConstantsConfig config;
  std::size_t queries = 2000;  // per cloud
  bool json = false;           // read by main.cpp through the option
};

nlohmann::json ConstantsJson(const classify::NoiseConstants& k) {
  return {{"d1", k.d1}, {"d2", k.d2}, {"inliers", k.inliers}, {"valid", k.valid}, {"usable", classify::Usable(k)}};
}

// Seed 002 §3.1.4: d1, d2 of eq. 18 from clouds with known normals (e.g. facet simulate --true-normals).
CommandOutput RunCalibrate(const CalibrateArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  classify::Validate(a.config);
  classify::NoiseConstantsSystem system;
  nlohmann::json per_cloud = nlohmann::json::array();
  for (const std::string& path : a.clouds) {
    RequireInputFile(path);
    const PointCloud cloud = io::ReadCloud(path);
    if (!cloud.HasNormals())
      throw UsageError(path + ": no known normals (fields normal_x normal_y normal_z; facet simulate --true-normals writes them)");
    const classify::NoiseConstantsSystem s = classify::BuildNoiseConstantsSystem(cloud, a.queries, a.config);
    per_cloud.push_back({{"cloud", path}, {"rows", s.rows.size()}});
    classify::Append(system, s);
  }
  const classify::NoiseConstantsResult r = classify::FitNoiseConstants(system, a.config);
  CommandOutput out;
  out.json = {{"clouds", per_cloud},
              {"rows", system.rows.size()},
              {"least_squares", ConstantsJson(r.least_squares)},
              {"ransac", ConstantsJson(r.ransac)},
              {"time_ms", MillisecondsSince(start)}};
  std::ostringstream s;
  s << system.rows.size() << " rows (eq. 19) from " << a.clouds.size() << " cloud(s): least squares d1 = "
    << r.least_squares.d1 << ", d2 = " << r.least_squares.d2 << "; RANSAC d1 = " << r.ransac.d1
    << ", d2 = " << r.ransac.d2 << " (" << r.ransac.inliers << " inliers)";
  if (!classify::Usable(r.ransac)) s << "\n  warning: the RANSAC constants are not usable (need d1 > 0, d2 >= 0)";
  if (!r.ransac.valid) {  // printed, exit 1: too few rows (flat or unlabelled surfaces only)
    s << "\n  error: no fit; curved surfaces with known normals are needed";
    out.summary = s.str();
    throw PartialFailure(out);
  }
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterClassify(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("classify", "terrain classes by scale selection and GMMs (seed 002)");
  sub->require_subcommand(1);

  CLI::App* train = sub->add_subcommand("train", "train one Gaussian mixture per class on labelled clouds");
  auto t = std::make_shared<TrainArgs>();
  classify::TrainConfig& c = t->config;
  train->add_option("clouds", t->clouds, "labelled clouds (any readable format)")->required();
  train->add_option("--labels-field", t->labels_field, "integer field with the labels")
      ->capture_default_str();
  train->add_option("--label-map", t->label_map,
                    "'source_id class_name' lines (default: labels are 1 vegetation, 2 surface, 3 linear)");
  train->add_option("-o,--output", t->output, "model file to write")->required();
  train
      ->add_option("--scale", t->scale,
                   "adaptive (eq. 18/20) | adaptive-grid (r* rounded to --radii, §4.4) | fixed (one radius) "
                   "| multi (most confident of --radii, §4.5) | multi-joint (naive Bayes over --radii)")
      ->capture_default_str();
  train->add_option("--radius", c.spec.fixed.radius_m,
                    "[m] radius of --scale fixed (default " + Number(c.spec.fixed.radius_m) + ")");
  train
      ->add_option("--radii", c.spec.multi_radii_m,
                   "[m] radii of --scale multi, multi-joint and adaptive-grid")
      ->delimiter(',');
  train->add_option(
      "--range", c.spec.selection.assumed_range_m,
      "[m] range for the noise model when the cloud has no sensor origin (0: distance to the sensor pose)");
  train
      ->add_option("--normalization", t->normalization,
                   "features: sum (eigenvalues / their sum) | raw (eq. 21 as written)")
      ->capture_default_str();
  train
      ->add_option("--neighborhoods", t->neighborhoods,
                   "exact (kd-tree searches) | grid (voxel-grid moments, fast; docs/classification.md)")
      ->capture_default_str();
  train->add_option("--share-cell", c.spec.grid.share_cell_m,
                    "[m] grid: points of one cell this size share their scale, 0 = per point (default " +
                        Number(c.spec.grid.share_cell_m) + ")");
  train->add_option("--grid-cells", c.spec.grid.cells_per_side,
                    "grid: cells per side of a neighbourhood's cube, 2..8 (default " +
                        Number(c.spec.grid.cells_per_side) + ")");
  train->add_option("--d1", c.spec.selection.d1,
                    "eq. 18 noise-term constant, e.g. from facet classify calibrate (default " +
                        Number(c.spec.selection.d1) + ")");
  train->add_option("--d2", c.spec.selection.d2,
                    "eq. 18 sigma^2-term constant (default " + Number(c.spec.selection.d2) + ")");
  train->add_option("--components", c.em.components,
                    "Gaussians per class (default " + Number(c.em.components) + ")");
  train->add_option("--max-points", c.max_queries_per_cloud,
                    "labelled points sampled per class and cloud (default " +
                        Number(static_cast<double>(c.max_queries_per_cloud)) + ")");
  train->add_option(
      "--max-samples", c.max_samples_per_class,
      "EM samples per class (default " + Number(static_cast<double>(c.max_samples_per_class)) + ")");
  train->add_flag("--uniform-priors", c.uniform_priors, "P(C) = 1/3 instead of the training frequencies");
  train->add_option("--seed", c.seed,
                    "sampling and initialisation seed (default " + Number(static_cast<double>(c.seed)) + ")");
  train->add_flag("--json", t->json, "print one JSON object");  // read by main.cpp through the option
  train->callback([&action, t] { action = [t] { return RunTrain(*t); }; });

  CLI::App* calibrate = sub->add_subcommand(
      "calibrate", "estimate d1, d2 of eq. 18 from clouds with known normals (seed 002 §3.1.4)");
  auto k = std::make_shared<CalibrateArgs>();
  calibrate->add_option("clouds", k->clouds, "clouds with known normals (normal_x/y/z), e.g. facet simulate --true-normals")
      ->required();
  calibrate->add_option("--queries", k->queries,
                        "points used per cloud, evenly spaced; 0 = all (default " +
                            Number(static_cast<double>(k->queries)) + ")");
  calibrate->add_option("--range", k->config.selection.assumed_range_m,
                        "[m] range for the noise model; 0 = distance to the cloud's sensor origin (default 0)");
  calibrate->add_option("--seed", k->config.seed,
                        "RANSAC seed (default " + Number(static_cast<double>(k->config.seed)) + ")");
  calibrate->add_flag("--json", k->json, "print one JSON object");  // read by main.cpp through the option
  calibrate->callback([&action, k] { action = [k] { return RunCalibrate(*k); }; });

  CLI::App* apply = sub->add_subcommand(
      "apply", "classify a cloud: adds fields class, confidence, support_radius and normals");
  auto a = std::make_shared<ApplyArgs>();
  apply->add_option("input", a->input, "cloud to classify")->required();
  apply->add_option("--model", a->model, "model from facet classify train")->required();
  apply->add_option("-o,--output", a->output, "output cloud (e.g. OUT.pcd)")->required();
  apply->add_flag("--json", a->json, "print one JSON object");
  apply->callback([&action, a] { action = [a] { return RunApply(*a); }; });
}

}  // namespace facet::cli
