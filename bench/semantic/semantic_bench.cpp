// Seed 003 §3–4 speed: labelling (relations compiled + solved) against SWI-Prolog running the
// same exported program in the same process tree, and the refinement of a simulated room with
// each optimizer. Timings are medians over --rounds rounds.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "facet/io/atomic_file.hpp"
#include "facet/io/label_image.hpp"
#include "facet/io/threedtk.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "facet/semantic/cube_mesh.hpp"
#include "facet/semantic/prolog_export.hpp"
#include "../report.hpp"
#include "semantic/planes_support.hpp"
#include "semantic/room_support.hpp"

namespace facet::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Milliseconds per labelling (CompileRelations + SolveLabelling), median of rounds of `reps`.
double FacetLabelMs(const std::vector<semantic::PlaneObservation>& planes, int rounds, int reps,
                    semantic::LabellingResult& result) {
  std::vector<double> times;
  for (int r = 0; r <= rounds; ++r) {  // round 0 warms up
    const auto t0 = Clock::now();
    for (int k = 0; k < reps; ++k)
      result = semantic::LabelPlanes(semantic::DefaultKnowledge(), planes);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / reps;
    if (r > 0) times.push_back(ms);
  }
  return Median(times);
}

struct PrologTiming {
  double ms = -1.0;  // per query; < 0: did not finish within the limit
  long min_wildcards = -1;
};

// SWI-Prolog's CPU time per facet_all query, measured inside SWI over `reps` queries per round.
PrologTiming PrologLabelMs(const std::string& swipl, const std::vector<semantic::PlaneObservation>& planes,
                           int rounds, int reps, int limit_s, const std::filesystem::path& dir) {
  PrologTiming t;
  const std::filesystem::path file = dir / ("program_" + std::to_string(planes.size()) + ".pl");
  std::ofstream(file) << semantic::ExportProlog(semantic::DefaultKnowledge(),
                                                semantic::CompileRelations(planes, {}))
                      << "\n:- use_module(library(time)).\n"
                         "bench_round(N) :- statistics(cputime,T0), forall(between(1,N,_), facet_all(_,_)),\n"
                         "    statistics(cputime,T1), T is (T1-T0)*1000/N, format(\"ms ~w~n\",[T]).\n"
                         "bench(R,N,L) :- catch(call_with_time_limit(L, (facet_all(K,_), format(\"k ~w~n\",[K]),\n"
                         "    forall(between(0,R,_), bench_round(N)))), _, format(\"timeout~n\")).\n";
  std::ostringstream cmd;
  cmd << "timeout " << limit_s + 5 << " " << swipl << " -q -g 'bench(" << rounds << "," << reps << "," << limit_s
      << ")' -t halt " << file << " 2>&1";
  FILE* pipe = popen(cmd.str().c_str(), "r");
  if (!pipe) return t;
  std::vector<double> times;
  char buf[512];
  bool first = true;
  while (std::fgets(buf, sizeof buf, pipe)) {
    const std::string line(buf);
    if (line.rfind("k ", 0) == 0) t.min_wildcards = std::stol(line.substr(2));
    if (line.rfind("ms ", 0) == 0) {
      if (!first) times.push_back(std::stod(line.substr(3)));  // the first round warms up
      first = false;
    }
  }
  pclose(pipe);
  if (!times.empty()) t.ms = Median(times);
  return t;
}

// The refined, axis-aligned cube mesh of a labelled scene (as `facet refine`, LM), ceiling left out,
// seen from above at 60° elevation, framing the labelled planes; triangles coloured by semantic label id + 1 (as the panoramas).
io::RgbImage ModelPicture(const semantic::ObservedScene& scene, const std::vector<std::size_t>& labels,
                          const semantic::RelationConfig& relations) {
  const semantic::Knowledge& k = semantic::DefaultKnowledge();
  semantic::RefineConfig c;
  c.relations = relations;
  c.wildcard_id = k.WildcardId();
  semantic::RefineResult r = semantic::RefineModel(semantic::ModelPlanes(scene, labels), c);
  const Eigen::Matrix3d R = semantic::AxisAlignment(r.planes, Eigen::Vector3d::UnitZ(), c.relations.orientation_tol_deg,
                                                    c.wildcard_id);
  r.planes = semantic::Rotate(r.planes, R);
  semantic::CubeMeshResult m = semantic::BuildCubeMesh(r.planes, semantic::ModelPlanePoints(scene, r.planes, R), c.wildcard_id);
  TriangleMesh view;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (std::size_t t = 0; t < m.mesh.triangles.size(); ++t) {
    const std::size_t label = r.planes[m.mesh.triangle_labels[t] - 1].label;
    if (k.LabelName(label) == "ceiling") continue;
    view.triangles.push_back(m.mesh.triangles[t]);
    view.triangle_labels.push_back(static_cast<std::uint32_t>(label + 1));
    if (label == c.wildcard_id) continue;  // the view frames the labelled planes
    for (const std::uint32_t v : m.mesh.triangles[t]) {
      lo = lo.cwiseMin(m.mesh.vertices.points[v].cast<double>());
      hi = hi.cwiseMax(m.mesh.vertices.points[v].cast<double>());
    }
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double radius = 0.5 * (hi - lo).norm(), elevation = 60.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d eye = centre + 1.3 * radius * Eigen::Vector3d(0, -std::cos(elevation), std::sin(elevation));
  const Eigen::Vector3d f = (centre - eye).normalized(), x = f.cross(Eigen::Vector3d::UnitZ()).normalized(), y = f.cross(x);
  view.vertices = m.mesh.vertices;
  for (auto& p : view.vertices.points) {
    const Eigen::Vector3d q = p.cast<double>() - eye;
    p = Eigen::Vector3f(static_cast<float>(x.dot(q)), static_cast<float>(y.dot(q)), static_cast<float>(f.dot(q)));
  }
  return io::RenderMeshLabels(view, CameraIntrinsics::FromFieldOfView(900, 700, 1.6, 1.3));
}

// Label counts (planes / points per label) of one labelling, for the report.
void PrintLabelCounts(const std::string& name, const semantic::ObservedScene& scene, const semantic::Labelling& l) {
  std::map<std::string, std::pair<std::size_t, std::size_t>> counts;
  for (std::size_t i = 0; i < scene.planes.size(); ++i) {
    auto& c = counts[semantic::DefaultKnowledge().LabelName(l.labels[i])];
    ++c.first;
    c.second += scene.planes[i].points;
  }
  std::printf("%s:", name.c_str());
  for (const auto& [label, c] : counts) std::printf(" %s %zu / %zu", label.c_str(), c.first, c.second);
  std::printf("\n");
}

// Panoramas of the Kurt3D scans coloured by semantic label (label id + 1; 0 = not in a plane).
void WriteKurt3dImages(const std::filesystem::path& dir) {
  const std::filesystem::path data = std::filesystem::path(FACET_SHARED_DATA_DIR) / "3dtk-kurt3d-scans/dat";
  std::filesystem::create_directories(dir);
  for (const char* scan : {"scan000", "scan001", "scan002"}) {
    const PointCloud cloud = io::Read3dtkScan(data / (std::string(scan) + ".3d"));
    const SegmentationResult seg = GrowRegionsOrganized(cloud, {});
    semantic::RelationConfig relations;  // up levelled on the data, as facet label / refine
    semantic::ObservedScene scene = semantic::ObserveScene(cloud, seg, relations);
    relations.up = semantic::LevelledUp(scene.planes, relations);
    semantic::RemeasureExtents(scene, relations);
    const semantic::LabellingResult r = semantic::LabelPlanes(semantic::DefaultKnowledge(), scene.planes, relations);
    if (r.labellings.empty()) continue;
    PrintLabelCounts(scan, scene, r.labellings[0]);
    std::vector<std::uint32_t> labels(cloud.size(), 0);
    for (std::size_t i = 0; i < labels.size() && !r.labellings.empty(); ++i)
      if (seg.labels[i] != 0) labels[i] = static_cast<std::uint32_t>(r.labellings[0].labels[seg.labels[i] - 1] + 1);
    io::WriteFileAtomically(dir / (std::string(scan) + "_labels.png"), io::EncodePngRgb(io::RenderLabels(cloud, labels)));
    io::WriteFileAtomically(dir / (std::string(scan) + "_model.png"),
                            io::EncodePngRgb(ModelPicture(scene, r.labellings[0].labels, relations)));
  }
  const semantic::ObservedScene room = semantic::testing::TwoRoomScans().scene;
  const semantic::LabellingResult r = semantic::LabelPlanes(semantic::DefaultKnowledge(), room.planes);
  if (!r.labellings.empty())
    io::WriteFileAtomically(dir / "room_model.png", io::EncodePngRgb(ModelPicture(room, r.labellings[0].labels, {})));
}

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) {
  using namespace facet;
  using namespace facet::bench;
  CLI::App app{"seed 003 labelling and refinement speed"};
  CommonOptions o;
  std::string swipl = "swipl";
  int limit_s = 20;
  AddCommonOptions(app, o);
  app.add_option("--swipl", swipl, "SWI-Prolog binary (default swipl)");
  app.add_option("--prolog-limit", limit_s, "seconds SWI-Prolog may take per scene (default 20)");
  std::string images;
  app.add_option("--images", images, "also write label panoramas of the Kurt3D scans into this folder");
  CLI11_PARSE(app, argc, argv);
  if (!images.empty()) WriteKurt3dImages(images);
  std::filesystem::create_directories(o.out);

  const semantic::ObservedScene room = semantic::testing::TwoRoomScans().scene;
  std::vector<semantic::PlaneObservation> room13(room.planes.begin(),
                                                 room.planes.begin() + std::min<std::ptrdiff_t>(13, std::ssize(room.planes)));
  struct Case {
    std::string name;
    std::vector<semantic::PlaneObservation> planes;
  };
  const std::vector<Case> cases = {{"simulated room, 2 scans", room13},
                                   {"random planes", semantic::testing::RandomPlanes(13, 5)},
                                   {"random planes", semantic::testing::RandomPlanes(100, 5)},
                                   {"simulated room, 2 scans, all planes", room.planes}};
  std::ostringstream md;
  nlohmann::json json = {{"labelling", nlohmann::json::array()}, {"refinement", nlohmann::json::array()}};
  md << "## Labelling (relations compiled + solved), median of " << o.rounds << " rounds\n\n"
     << "| scene | planes | nofeature (Facet / SWI) | Facet [ms] | SWI-Prolog [ms] | SWI / Facet |\n"
     << "|---|---|---|---|---|---|\n";
  for (const Case& c : cases) {
    semantic::LabellingResult r;
    const int reps = c.planes.size() > 50 ? 20 : 200;
    const double facet_ms = FacetLabelMs(c.planes, o.rounds, reps, r);
    const PrologTiming p = PrologLabelMs(swipl, c.planes, o.rounds, c.planes.size() > 50 ? 1 : 20, limit_s, o.out);
    const long k = r.labellings.empty() ? -1 : static_cast<long>(r.labellings[0].wildcards);
    md << "| " << c.name << " | " << c.planes.size() << " | " << k << " / " << p.min_wildcards << " | " << facet_ms
       << " | " << (p.ms < 0 ? "> " + std::to_string(limit_s) + " s (stopped)" : std::to_string(p.ms)) << " | "
       << (p.ms < 0 ? std::string("-") : std::to_string(p.ms / facet_ms)) << " |\n";
    json["labelling"].push_back({{"scene", c.name}, {"planes", c.planes.size()}, {"facet_ms", facet_ms},
                                 {"swipl_ms", p.ms}, {"facet_nofeature", k}, {"swipl_nofeature", p.min_wildcards},
                                 {"status", semantic::ToString(r.status)}, {"nodes", r.nodes}});
  }
  // Refinement of the two-scan room with every optimizer.
  const semantic::LabellingResult labels = semantic::LabelPlanes(semantic::DefaultKnowledge(), room.planes);
  const std::vector<semantic::ModelPlane> planes = semantic::ModelPlanes(room, labels.labellings.at(0).labels);
  md << "\n## Refinement of the simulated room (" << planes.size() << " planes, merge + minimise E)\n\n"
     << "| optimizer | E before | E after | evaluations | worst constraint after [deg] | time [ms] |\n"
     << "|---|---|---|---|---|---|\n";
  for (const semantic::Optimizer opt :
       {semantic::Optimizer::kPowell, semantic::Optimizer::kSimplex, semantic::Optimizer::kLevenbergMarquardt}) {
    semantic::RefineConfig config;
    config.optimizer = opt;
    config.wildcard_id = semantic::DefaultKnowledge().WildcardId();
    std::vector<double> times;
    semantic::RefineResult r;
    for (int round = 0; round <= o.rounds; ++round) {
      const auto t0 = Clock::now();
      r = semantic::RefineModel(planes, config);
      if (round > 0) times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    md << "| " << semantic::ToString(opt) << " | " << r.energy_before << " | " << r.energy_after << " | "
       << r.evaluations << " | " << r.max_violation_after_deg << " | " << Median(times) << " |\n";
    json["refinement"].push_back({{"optimizer", semantic::ToString(opt)}, {"energy_before", r.energy_before},
                                  {"energy_after", r.energy_after}, {"evaluations", r.evaluations},
                                  {"max_violation_deg", r.max_violation_after_deg}, {"ms", Median(times)}});
  }
  WriteReport(o, "semantic", md.str(), json);
  return 0;
}
