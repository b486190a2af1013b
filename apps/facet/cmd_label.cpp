// facet label IN|PLANES.json: semantic labels of the planes (seed 003 §3) from a knowledge file.
#include <chrono>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "facet/semantic/doors.hpp"
#include "semantic_input.hpp"

namespace facet::cli {

namespace {

struct LabelOptions {
  std::string input;
  std::string knowledge;
  std::string up = "0,0,1";
  bool no_level = false;
  bool json = false;
};

CommandOutput RunLabel(const LabelOptions& o) {
  const semantic::Knowledge knowledge = KnowledgeOption(o.knowledge);
  semantic::RelationConfig relations;
  relations.up = UpOption(o.up);
  const SemanticInput in = ReadSemanticInput(o.input, relations, !o.no_level);
  const auto start = std::chrono::steady_clock::now();  // relations + search
  const semantic::LabellingResult r = semantic::LabelPlanes(knowledge, in.scene.planes, relations);
  const double time_ms = MillisecondsSince(start);

  const semantic::Labelling* best = r.labellings.empty() ? nullptr : &r.labellings.front();
  nlohmann::json planes = nlohmann::json::array();
  std::ostringstream s;
  s << o.input << ": " << in.scene.planes.size() << " planes, " << semantic::ToString(r.status);
  for (std::size_t k = 0; k < in.scene.planes.size(); ++k) {
    const semantic::PlaneObservation& p = in.scene.planes[k];
    const std::string label = best ? knowledge.LabelName(best->labels[k]) : "";
    planes.push_back({{"id", k + 1},
                      {"normal", {p.plane.normal.x(), p.plane.normal.y(), p.plane.normal.z()}},
                      {"d", p.plane.d},
                      {"points", p.points},
                      {"label", best ? nlohmann::json(label) : nlohmann::json(nullptr)}});
    s << "\n  " << k + 1 << ": " << (best ? label : "-") << " (" << p.points << " points)";
  }
  // Doors that are only a gap in a wall (needs the points: not for a planes JSON).
  nlohmann::json doors = nlohmann::json::array();
  const int wall = knowledge.LabelId("wall"), floor_label = knowledge.LabelId("floor");
  if (best && in.cloud && wall >= 0 && floor_label >= 0) {
    const std::vector<semantic::ModelPlane> model = semantic::ModelPlanes(in.scene, best->labels);
    for (const semantic::Door& d : semantic::FindDoorGaps(model, in.scene.points, static_cast<std::size_t>(wall),
                                                          static_cast<std::size_t>(floor_label), relations.up)) {
      doors.push_back({{"wall_id", d.wall + 1},
                       {"width_m", d.width_m},
                       {"height_m", d.height_m},
                       {"center", {d.center.x(), d.center.y(), d.center.z()}}});
      s << "\n  door gap in wall " << d.wall + 1 << ": " << d.width_m << " x " << d.height_m << " m";
    }
  }
  const std::size_t nofeature = best ? best->wildcards : 0;
  s << "\n" << nofeature << " " << (knowledge.wildcard.empty() ? "unlabelled" : knowledge.wildcard) << ", "
    << r.equally_good << " equally good labelling(s), " << time_ms << " ms";
  CommandOutput out;
  out.json = {{"planes", planes},
              {"nofeature", nofeature},
              {"time_ms", time_ms},
              {"status", semantic::ToString(r.status)},
              {"equally_good", r.equally_good},
              {"doors", doors},
              {"up", {relations.up.x(), relations.up.y(), relations.up.z()}}};
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterLabel(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("label", "semantic labels of the planes (wall, floor, ...) from a knowledge file");
  auto o = std::make_shared<LabelOptions>();
  sub->add_option("IN", o->input, "point file (segmented by region growing) or planes JSON from facet planes -o")
      ->required();
  sub->add_option("--knowledge", o->knowledge,
                  "knowledge file of Prolog facts (default: config/knowledge/indoor.pl, seed 003 fig. 2)");
  sub->add_option("--up", o->up, "up axis of the scene X,Y,Z (default " + o->up + ")");
  sub->add_flag("--no-level", o->no_level,
                "use --up as given (default: level it on the largest plane within the horizontal tolerance of it)");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() { return RunLabel(*o); }; });
}

}  // namespace facet::cli
