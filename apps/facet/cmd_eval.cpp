// facet eval segmentation: SegComp metrics of a predicted labelling against ground truth.
#include <sstream>

#include "cli_common.hpp"
#include "facet/evaluation/segcomp.hpp"
#include "facet/io/cloud_io.hpp"

namespace facet::cli {
namespace {

/// The labels of `field` ("label" or the name of an integer extra field such as plane_id).
std::vector<std::uint32_t> LabelsOf(const PointCloud& cloud, const std::string& field, const std::string& file) {
  if (field == "label" && cloud.HasLabels()) return cloud.labels;
  const ExtraField* f = cloud.FindExtra(field);
  if (f == nullptr || f->count != 1 || IsFloatingPoint(f->type)) {
    std::string names;
    for (const auto& n : cloud.FieldNames()) names += " " + n;
    throw UsageError(file + ": no integer field '" + field + "' (fields:" + names + ")");
  }
  std::vector<std::uint32_t> out(f->values.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = f->values[i] > 0 ? static_cast<std::uint32_t>(f->values[i]) : 0u;
  return out;
}

nlohmann::json ToJson(const evaluation::SegCompResult& r) {
  nlohmann::json j = {{"tolerance", r.tolerance},       {"truth_regions", r.truth_regions},
                      {"machine_regions", r.machine_regions}, {"correct", r.correct},
                      {"over_segmented", r.over_segmented},   {"under_segmented", r.under_segmented},
                      {"missed", r.missed},                   {"noise", r.noise}};
  return j;
}

}  // namespace

void AddEvalClassification(CLI::App& eval, Action& action);  // cmd_eval_classification.cpp

void RegisterEval(CLI::App& app, Action& action) {
  CLI::App* eval = app.add_subcommand("eval", "evaluate results against ground truth");
  eval->require_subcommand(1);
  RegisterEvalTrajectory(eval, action);
  CLI::App* seg = eval->add_subcommand("segmentation", "SegComp metrics (Hoover et al. 1996) of a plane labelling");
  struct Args {
    std::string pred, gt, pred_field = "label", gt_field = "label";
    double tolerance = 0.8;
  };
  auto a = std::make_shared<Args>();
  seg->add_option("--pred", a->pred, "predicted labels (e.g. LABELS.pcd from facet planes)")->required();
  seg->add_option("--gt", a->gt, "ground truth with a label field, same points and order")->required();
  seg->add_option("--gt-field", a->gt_field, "ground-truth field (label, plane_id, ...)")->capture_default_str();
  seg->add_option("--pred-field", a->pred_field, "prediction field")->capture_default_str();
  seg->add_option("--tolerance", a->tolerance, "overlap tolerance T in (0.5, 1]")->capture_default_str();
  auto json_flag = std::make_shared<bool>(false);  // read by main.cpp through the option
  seg->add_flag("--json", *json_flag, "print one JSON object");
  AddEvalClassification(*eval, action);
  seg->callback([&action, a, json_flag] {
    action = [a]() -> CommandOutput {
      RequireInputFile(a->pred);
      RequireInputFile(a->gt);
      const PointCloud pred = io::ReadCloud(a->pred);
      const PointCloud gt = io::ReadCloud(a->gt);
      if (pred.size() != gt.size())
        throw UsageError(a->pred + " has " + std::to_string(pred.size()) + " points but " + a->gt + " has " +
                         std::to_string(gt.size()));
      const auto machine = LabelsOf(pred, a->pred_field, a->pred);
      const auto truth = LabelsOf(gt, a->gt_field, a->gt);
      evaluation::SegCompConfig config;
      config.tolerance = a->tolerance;
      const auto r = evaluation::CompareSegmentations(machine, truth, &gt, config);
      std::vector<double> sweep_t;
      for (int k = 51; k <= 95; k += 4) sweep_t.push_back(k / 100.0);
      CommandOutput out;
      out.json = ToJson(r);
      out.json["angle_error_mean_deg"] = r.angle_error_mean_deg ? nlohmann::json(*r.angle_error_mean_deg) : nullptr;
      out.json["angle_error_std_deg"] = r.angle_error_std_deg ? nlohmann::json(*r.angle_error_std_deg) : nullptr;
      out.json["angle_pairs"] = r.angle_pairs;
      out.json["missed_labels"] = r.missed_labels;
      out.json["noise_labels"] = r.noise_labels;
      nlohmann::json detections = nlohmann::json::array();
      for (const auto& c : r.correct_detections)
        detections.push_back({{"pred", c.machine_label}, {"gt", c.truth_label}, {"overlap", c.overlap}});
      out.json["correct_detections"] = detections;
      nlohmann::json curve = nlohmann::json::array();
      for (const auto& s : evaluation::SweepTolerance(machine, truth, sweep_t)) curve.push_back(ToJson(s));
      out.json["sweep"] = curve;
      std::ostringstream s;
      s << "SegComp at T = " << r.tolerance << ": " << r.truth_regions << " ground-truth regions, "
        << r.machine_regions << " predicted\n  correct " << r.correct << ", over-segmented " << r.over_segmented
        << ", under-segmented " << r.under_segmented << ", missed " << r.missed << ", noise " << r.noise;
      if (r.angle_error_mean_deg)
        s << "\n  angle error " << *r.angle_error_mean_deg << " ± " << *r.angle_error_std_deg << " deg over "
          << r.angle_pairs << " adjacent pairs";
      out.summary = s.str();
      return out;
    };
  });
}

}  // namespace facet::cli
