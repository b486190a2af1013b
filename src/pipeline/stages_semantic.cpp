// The semantic stages: labels of the planes from the knowledge file (seed 003 §3) and the
// constrained refinement of the labelled model (§4).
#include <map>

#include "facet/semantic/labelling.hpp"
#include "facet/semantic/refine.hpp"
#include "run_context.hpp"
#include "viewer_scene.hpp"

namespace facet::pipeline::detail {
namespace {

semantic::RelationConfig Relations(const RunContext& ctx) {
  semantic::RelationConfig r = ctx.config->labels.relations;
  const std::string& up = ctx.config->labels.up;
  r.up = up == "auto" ? (ctx.camera_frames ? Eigen::Vector3d(0, -1, 0) : Eigen::Vector3d(0, 0, 1)) : *ParseUpAxis(up);
  return r;
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string SemanticLabelHex(const std::string& name, std::size_t id) {
  if (name == "wall") return "#a0a0a0";
  if (name == "floor") return "#8b5a2b";
  if (name == "ceiling") return "#e8e8e8";
  if (name == "door") return "#3060d0";
  if (name == "nofeature") return "#505050";
  return LabelHex(static_cast<std::uint32_t>(40 + id));
}

void RunLabelStage(RunContext& ctx, StageReport& report) {
  const LabelStageConfig& c = ctx.config->labels;
  ctx.knowledge = c.knowledge.empty() ? semantic::DefaultKnowledge() : semantic::LoadKnowledge(c.knowledge);
  const semantic::RelationConfig relations = Relations(ctx);
  ctx.scene = semantic::ObserveScene(ctx.cloud, ctx.planes->segmentation, relations);
  ctx.labelling = semantic::LabelPlanes(*ctx.knowledge, ctx.scene->planes, relations, c.labelling);
  const semantic::Knowledge& k = *ctx.knowledge;
  ctx.plane_labels.assign(ctx.scene->planes.size(), k.WildcardId());
  if (!ctx.labelling->labellings.empty()) ctx.plane_labels = ctx.labelling->labellings.front().labels;
  nlohmann::json planes = nlohmann::json::array();
  std::map<std::string, std::size_t> counts;
  for (std::size_t p = 0; p < ctx.scene->planes.size(); ++p) {
    const semantic::PlaneObservation& o = ctx.scene->planes[p];
    const std::string& name = k.LabelName(ctx.plane_labels[p]);
    ++counts[name];
    planes.push_back({{"id", p + 1}, {"normal", Vec(o.plane.normal)}, {"d", o.plane.d}, {"points", o.points},
                      {"label", name}});
  }
  const std::size_t wildcards = ctx.labelling->labellings.empty() ? ctx.scene->planes.size()
                                                                  : ctx.labelling->labellings.front().wildcards;
  nlohmann::json file = {{"planes", planes}, {"nofeature", wildcards},
                         {"status", semantic::ToString(ctx.labelling->status)},
                         {"equally_good", ctx.labelling->equally_good}, {"up", Vec(relations.up)}};
  WriteOutput(ctx, report, "semantic.json", file.dump(2) + "\n");
  report.summary = {{"status", semantic::ToString(ctx.labelling->status)}, {"labels", counts},
                    {"nofeature", wildcards}, {"equally_good", ctx.labelling->equally_good},
                    {"search_nodes", ctx.labelling->nodes}, {"up", Vec(relations.up)},
                    {"knowledge", c.knowledge.empty() ? "default (config/knowledge/indoor.pl)" : c.knowledge}};
  if (ctx.labelling->labellings.empty())
    report.message = "no consistent labelling (" + semantic::ToString(ctx.labelling->status) + ")";
}

void RunRefinementStage(RunContext& ctx, StageReport& report) {
  semantic::RefineConfig c = ctx.config->labels.refinement;
  c.relations = Relations(ctx);
  c.wildcard_id = ctx.knowledge->WildcardId();
  ctx.refinement = semantic::RefineModel(semantic::ModelPlanes(*ctx.scene, ctx.plane_labels), c);
  const semantic::RefineResult& r = *ctx.refinement;
  nlohmann::json planes = nlohmann::json::array();
  for (const semantic::ModelPlane& p : r.planes) {
    nlohmann::json members = nlohmann::json::array();
    for (const std::size_t m : p.members) members.push_back(m + 1);
    planes.push_back({{"normal", Vec(p.plane.normal)}, {"d", p.plane.d}, {"label", ctx.knowledge->LabelName(p.label)},
                      {"points", p.points}, {"planes", members}});
  }
  WriteOutput(ctx, report, "refined_planes.json", nlohmann::json{{"planes", planes}}.dump(2) + "\n");
  report.summary = {{"status", semantic::ToString(r.status)},
                    {"optimizer", semantic::ToString(c.optimizer)},
                    {"energy_before", r.energy_before},
                    {"energy_after", r.energy_after},
                    {"evaluations", r.evaluations},
                    {"rms_before_m", r.rms_before_m},
                    {"rms_after_m", r.rms_after_m},
                    {"max_violation_before_deg", r.max_violation_before_deg},
                    {"max_violation_after_deg", r.max_violation_after_deg},
                    {"constraints", r.constraints.size()},
                    {"merged_away", r.merged_away}};
}

}  // namespace facet::pipeline::detail
