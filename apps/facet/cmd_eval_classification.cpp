// facet eval classification: confusion matrix, per-class precision and recall, accuracy.
#include <iomanip>
#include <sstream>

#include "cli_common.hpp"
#include "facet/classify/confusion.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/classify/voxel_votes.hpp"
#include "facet/io/cloud_io.hpp"

namespace facet::cli {
namespace {

struct Args {
  std::string pred, gt, pred_field = "class", gt_field = "label", label_map;
  double voxel_m = 0.0;  // > 0: score voxels of this edge (majority classes), seed 002 §4
};

std::vector<std::uint32_t> FieldOf(const PointCloud& cloud, const std::string& field,
                                   const std::string& file) {
  try {
    return classify::IntegerField(cloud, field);
  } catch (const std::invalid_argument& e) {
    throw UsageError(file + ": " + e.what());
  }
}

nlohmann::json Optional(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

CommandOutput Run(const Args& a) {
  RequireInputFile(a.pred);
  RequireInputFile(a.gt);
  if (!a.label_map.empty()) RequireInputFile(a.label_map);
  const classify::LabelMap map =
      a.label_map.empty() ? classify::IdentityLabelMap() : classify::ReadLabelMap(a.label_map);
  const PointCloud pred = io::ReadCloud(a.pred);
  const PointCloud gt = io::ReadCloud(a.gt);
  if (pred.size() != gt.size())
    throw UsageError(a.pred + " has " + std::to_string(pred.size()) + " points but " + a.gt + " has " +
                     std::to_string(gt.size()));
  const auto predicted = FieldOf(pred, a.pred_field, a.pred);
  for (std::size_t i = 0; i < predicted.size(); ++i)
    if (predicted[i] > classify::kClassCount)
      throw UsageError(a.pred + ": point " + std::to_string(i) + " has " + a.pred_field + " " +
                       std::to_string(predicted[i]) + " (expected 0..3)");
  const auto truth = classify::MapLabels(FieldOf(gt, a.gt_field, a.gt), map);
  if (!(a.voxel_m >= 0) || !std::isfinite(a.voxel_m))
    throw UsageError("eval classification: --voxel must be >= 0, got " + Number(a.voxel_m));
  classify::VoxelVotes votes;
  if (a.voxel_m > 0) votes = classify::VoteInVoxels(gt, predicted, truth, a.voxel_m);
  const classify::ClassificationScores s = a.voxel_m > 0 ? classify::ScoreClassification(votes.predicted, votes.truth)
                                                         : classify::ScoreClassification(predicted, truth);
  const char* unit = a.voxel_m > 0 ? "voxels" : "points";
  CommandOutput out;
  nlohmann::json matrix = nlohmann::json::array();
  for (std::uint32_t t = 1; t <= classify::kClassCount; ++t) {
    nlohmann::json row = nlohmann::json::array();
    for (std::uint32_t p = 0; p <= classify::kClassCount; ++p) row.push_back(s.counts[t][p]);
    matrix.push_back(row);
  }
  out.json = {{"accuracy", s.accuracy},
              {"evaluated", s.evaluated},
              {"ignored", s.ignored},
              {"unclassified", s.unclassified},
              {"confusion", matrix},
              {"confusion_rows", "truth vegetation, surface, linear"},
              {"confusion_columns", "predicted unclassified, vegetation, surface, linear"},
              {"unit", unit}};
  if (a.voxel_m > 0) {
    out.json["voxel_m"] = a.voxel_m;
    out.json["skipped_points"] = votes.skipped_points;
  }
  std::ostringstream text;
  text << std::fixed << std::setprecision(4) << "accuracy " << s.accuracy << " over " << s.evaluated << " "
       << unit;
  if (a.voxel_m > 0) text << " of " << a.voxel_m << " m";
  text << " (" << s.ignored << " ignored, " << s.unclassified << " unclassified)\n"
       << "truth \\ pred   none  vegetation  surface  linear   precision  recall\n";
  for (const classify::ClassScores& c : s.classes) {
    out.json["classes"][classify::ClassName(c.class_id)] = {{"truth", c.truth},
                                                            {"predicted", c.predicted},
                                                            {"correct", c.correct},
                                                            {"precision", Optional(c.precision)},
                                                            {"recall", Optional(c.recall)}};
    text << std::setw(12) << classify::ClassName(c.class_id);
    for (std::uint32_t p = 0; p <= classify::kClassCount; ++p)
      text << std::setw(10) << s.counts[c.class_id][p];
    text << std::setw(10) << (c.precision ? *c.precision : 0.0) << std::setw(9)
         << (c.recall ? *c.recall : 0.0) << "\n";
  }
  out.summary = text.str();
  return out;
}

}  // namespace

void AddEvalClassification(CLI::App& eval, Action& action) {
  CLI::App* sub =
      eval.add_subcommand("classification", "confusion matrix, precision, recall and accuracy of classes");
  auto a = std::make_shared<Args>();
  sub->add_option("--pred", a->pred, "classified cloud (from facet classify apply)")->required();
  sub->add_option("--gt", a->gt, "ground truth with a label field, same points and order")->required();
  sub->add_option("--gt-field", a->gt_field, "ground-truth field")->capture_default_str();
  sub->add_option("--pred-field", a->pred_field, "prediction field (class ids 0..3)")->capture_default_str();
  sub->add_option("--label-map", a->label_map,
                  "maps ground-truth ids to classes (default: they are 1..3 already)");
  sub->add_option("--voxel", a->voxel_m,
                  "[m] score voxels of this edge instead of points (majority classes; seed 002 uses 0.1); 0 = points");
  auto json_flag = std::make_shared<bool>(false);
  sub->add_flag("--json", *json_flag, "print one JSON object");
  sub->callback([&action, a, json_flag] { action = [a] { return Run(*a); }; });
}

}  // namespace facet::cli
