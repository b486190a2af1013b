// facet refine IN: labels, merges and refines the planes under the net's constraints (seed 003
// §4), aligns the model with the axes and writes it as a PLY mesh.
#include <chrono>
#include <memory>
#include <numbers>
#include <sstream>

#include "cli_common.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/ply.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/outline.hpp"
#include "facet/semantic/cube_mesh.hpp"
#include "semantic_input.hpp"

namespace facet::cli {

namespace {

struct RefineOptions {
  std::string input;
  std::string optimizer = "lm";
  std::string output;
  std::string knowledge;
  std::string up = "0,0,1";
  std::string mesh = "cubes";
  double cube_m = semantic::CubeMeshConfig{}.cube_m;
  bool no_level = false;
  bool json = false;
};

semantic::Optimizer OptimizerNamed(const std::string& name) {
  if (name == "powell") return semantic::Optimizer::kPowell;
  if (name == "simplex") return semantic::Optimizer::kSimplex;
  if (name == "lm") return semantic::Optimizer::kLevenbergMarquardt;
  throw UsageError("refine: --optimizer must be powell, simplex or lm, got '" + name + "'");
}

// 0xAARRGGBB per label: wall grey, floor brown, ceiling white, door blue, others by plane colour.
std::uint32_t LabelColour(const std::string& label, std::uint32_t plane_id) {
  if (label == "wall") return 0xFFA0A0A0u;
  if (label == "floor") return 0xFF8B5A2Bu;
  if (label == "ceiling") return 0xFFF0F0F0u;
  if (label == "door") return 0xFF3060D0u;
  return polygon::PlaneColor(plane_id);
}

// Triangles labelled by model plane id get their plane's label colour.
void ColourByLabel(TriangleMesh& mesh, const semantic::RefineResult& r, const semantic::Knowledge& knowledge) {
  mesh.triangle_rgba.resize(mesh.triangles.size(), 0xFFFFFFFFu);
  for (std::size_t t = 0; t < mesh.triangle_labels.size(); ++t) {
    const std::uint32_t id = mesh.triangle_labels[t];
    if (id >= 1 && id <= r.planes.size())
      mesh.triangle_rgba[t] = LabelColour(knowledge.LabelName(r.planes[id - 1].label), id);
  }
}

// The aligned cloud's points labelled by merged plane, outlined and meshed.
TriangleMesh BuildMesh(const PointCloud& cloud, const SegmentationResult& seg, const semantic::RefineResult& r,
                       const Eigen::Matrix3d& R, const semantic::Knowledge& knowledge) {
  std::vector<std::uint32_t> merged_of(seg.planes.size() + 1, 0);
  std::vector<Plane> planes;
  for (std::size_t m = 0; m < r.planes.size(); ++m) {
    planes.push_back(r.planes[m].plane);
    for (const std::size_t k : r.planes[m].members) merged_of[k + 1] = static_cast<std::uint32_t>(m + 1);
  }
  PointCloud aligned = PointCloud::Organized(cloud.width, cloud.height);
  aligned.points = cloud.points;
  for (auto& p : aligned.points)
    if (p.allFinite()) p = (R * p.cast<double>()).cast<float>();
  std::vector<std::uint32_t> labels(seg.labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = merged_of[seg.labels[i]];
  TriangleMesh mesh = polygon::BuildModelMesh(polygon::ExtractOutlines(aligned, labels, planes).AllPolygons());
  ColourByLabel(mesh, r, knowledge);
  return mesh;
}

CommandOutput RunRefine(const RefineOptions& o) {
  const semantic::Optimizer optimizer = OptimizerNamed(o.optimizer);
  if (o.mesh != "cubes" && o.mesh != "polygons")
    throw UsageError("refine: --mesh must be cubes or polygons, got '" + o.mesh + "'");
  semantic::CubeMeshConfig cubes;
  cubes.cube_m = o.cube_m;
  if (!(o.cube_m > 0) || !std::isfinite(o.cube_m)) throw UsageError("refine: --cube must be > 0 [m]");
  const std::string ext = std::filesystem::path(o.input).extension().string();
  if (ext == ".json") throw UsageError("refine: IN must be a point file (the refinement needs the points)");
  const semantic::Knowledge knowledge = KnowledgeOption(o.knowledge);
  semantic::RefineConfig config;
  config.optimizer = optimizer;
  config.relations.up = UpOption(o.up);
  config.wildcard_id = knowledge.WildcardId();
  const SemanticInput in = ReadSemanticInput(o.input, config.relations, !o.no_level);
  const auto start = std::chrono::steady_clock::now();  // labelling + merge + optimisation + alignment
  const semantic::LabellingResult labels = semantic::LabelPlanes(knowledge, in.scene.planes, config.relations);
  std::vector<std::size_t> best(in.scene.planes.size(), knowledge.WildcardId());
  if (!labels.labellings.empty()) best = labels.labellings.front().labels;
  const semantic::RefineResult r = semantic::RefineModel(semantic::ModelPlanes(in.scene, best), config);
  const Eigen::Matrix3d R = semantic::AxisAlignment(r.planes, UpOption(o.up),  // onto the world axis
                                                    config.relations.orientation_tol_deg, config.wildcard_id);
  const double time_ms = MillisecondsSince(start);
  const double alignment_deg =
      std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  semantic::RefineResult aligned = r;
  aligned.planes = semantic::Rotate(r.planes, R);
  TriangleMesh mesh;
  semantic::CubeMeshResult cube_mesh;
  if (o.mesh == "cubes") {
    cube_mesh = semantic::BuildCubeMesh(aligned.planes, semantic::ModelPlanePoints(in.scene, aligned.planes, R),
                                        config.wildcard_id, cubes);
    mesh = std::move(cube_mesh.mesh);
    ColourByLabel(mesh, aligned, knowledge);
  } else {
    mesh = BuildMesh(*in.cloud, *in.segmentation, aligned, R, knowledge);
  }
  io::WriteFileAtomically(o.output, io::EncodePly(mesh));

  CommandOutput out;
  out.json = {{"optimizer", semantic::ToString(optimizer)},
              {"status", semantic::ToString(r.status)},
              {"labelling_status", semantic::ToString(labels.status)},
              {"planes_in", in.scene.planes.size()},
              {"planes_out", r.planes.size()},
              {"constraints", r.constraints.size()},
              {"energy_before", r.energy_before},
              {"energy_after", r.energy_after},
              {"evaluations", r.evaluations},
              {"max_violation_before_deg", r.max_violation_before_deg},
              {"max_violation_deg", r.max_violation_after_deg},
              {"rms_before_m", r.rms_before_m},
              {"rms_m", r.rms_after_m},
              {"alignment_deg", alignment_deg},
              {"up", {config.relations.up.x(), config.relations.up.y(), config.relations.up.z()}},
              {"mesh", o.mesh},
              {"triangles", mesh.triangles.size()},
              {"time_ms", time_ms}};
  if (o.mesh == "cubes") {
    out.json["cube_m"] = o.cube_m;
    out.json["cubes"] = cube_mesh.cubes;
    out.json["mesh_status"] = semantic::ToString(cube_mesh.status);
  }
  std::ostringstream s;
  s << o.input << ": " << in.scene.planes.size() << " planes -> " << r.planes.size() << " after merging, "
    << r.constraints.size() << " constraints (" << semantic::ToString(r.status) << ")\n"
    << semantic::ToString(optimizer) << ": E " << r.energy_before << " -> " << r.energy_after << " in "
    << r.evaluations << " evaluations; worst constraint " << r.max_violation_before_deg << "° -> "
    << r.max_violation_after_deg << "°; rms " << r.rms_before_m << " -> " << r.rms_after_m << " m\n"
    << "aligned by " << alignment_deg << "°, " << mesh.triangles.size() << " triangles -> " << o.output << ", "
    << time_ms << " ms";
  out.summary = s.str();
  return out;
}

}  // namespace

void RegisterRefine(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("refine", "label, merge and refine planes under the net's constraints; PLY model");
  auto o = std::make_shared<RefineOptions>();
  const semantic::RefineConfig defaults;
  sub->add_option("IN", o->input, "point file (segmented by region growing)")->required();
  sub->add_option("--optimizer", o->optimizer,
                  "powell (NLopt PRAXIS), simplex (NLopt Nelder-Mead) or lm (Ceres Levenberg-Marquardt; default " +
                      o->optimizer + "); at most " + std::to_string(defaults.max_evaluations) + " evaluations");
  sub->add_option("-o,--output", o->output, "write the refined, axis-aligned model as a PLY mesh")->required();
  sub->add_option("--mesh", o->mesh, "cubes (octree leaf cubes snapped onto the planes, seed 003 fig. 4; default) or "
                                     "polygons (the polygon module's outlines)");
  sub->add_option("--cube", o->cube_m, "cube edge of the octree mesh [m] (default " + Number(o->cube_m) + ")");
  sub->add_option("--knowledge", o->knowledge, "knowledge file (default: config/knowledge/indoor.pl)");
  sub->add_option("--up", o->up, "up axis of the scene X,Y,Z (default " + o->up + ")");
  sub->add_flag("--no-level", o->no_level,
                "use --up as given (default: level it on the largest plane within the horizontal tolerance of it)");
  sub->add_flag("--json", o->json, "print one JSON object");
  sub->callback([&action, o] { action = [o]() { return RunRefine(*o); }; });
}

}  // namespace facet::cli
