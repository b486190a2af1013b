// The field benchmark (issue 8): the per-frame pipeline on 204×204 CamCube frames (decode →
// filter → register → voxel update → obstacle decision, target ≤ 4 ms single thread), 3D
// morphology on a 256³ grid (target ≤ 50 ms), and inserting the same frames into Facet's sparse
// voxel grid and into an OctoMap OcTree (updateNode per point, no ray casting) at 5 cm. Medians
// over rounds of thread CPU time (the stage times inside the pipeline are wall clock); run
// pinned to one core.
//
//   facet_bench_field [--out DIR] [--rounds N]
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <functional>
#include <random>
#include <sstream>

#include "../report.hpp"
#include "facet/field/field_pipeline.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"

#ifdef FACET_BENCH_WITH_OCTOMAP
#include <octomap/OcTree.h>
#endif

namespace facet::bench {
namespace {

// CPU time of this thread: the machine is shared with other builds, and wall clock would count
// their time slices too.
struct Clock {
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  }
};
double Ms(double t) { return Clock::now() - t; }
double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Frames {
  std::vector<PointCloud> clouds;
  std::vector<sensor::TofPhaseImages> raw;
  std::vector<Pose3> poses;
};

Frames Simulate(std::size_t n) {
  Frames f;
  const sensor::FieldRowsConfig scene;
  const sensor::RayCaster caster(sensor::MakeFieldRows(scene));
  for (const Pose3& body : sensor::FieldRowsPath(scene, n)) {
    f.poses.push_back(sensor::CameraPose(body));
    f.clouds.push_back(sensor::SimulateRangeCamera(caster, sensor::CamCube2Camera(), f.poses.back(),
                                                   sensor::FrameSeed(1, f.clouds.size())));
    f.raw.push_back(sensor::SimulateTofRaw(f.clouds.back(), sensor::TofRawConfig{}, f.clouds.size()));
  }
  return f;
}

// A 256³ box holding a noisy sphere shell and 2 % random specks.
voxel::BitGrid MorphologyGrid() {
  voxel::BitGrid g({0, 0, 0}, 256, 256, 256);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::uint32_t z = 0; z < 256; ++z)
    for (std::uint32_t y = 0; y < 256; ++y)
      for (std::uint32_t x = 0; x < 256; ++x) {
        const double r = std::hypot(x - 128.0, y - 128.0, z - 128.0);
        if ((r > 90 && r < 100 && u(rng) < 0.9) || u(rng) < 0.02) g.Set(x, y, z);
      }
  return g;
}

int Run(int argc, char** argv) {
  CLI::App app("facet field benchmark");
  CommonOptions options;
  AddCommonOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  const Frames frames = Simulate(20);
  const CameraIntrinsics camera = sensor::IntrinsicsOf(sensor::CamCube2Camera());
  std::ostringstream md;
  nlohmann::json json;

  // 1. The per-frame pipeline, rounds over the same 20 frames (a fresh map each round).
  std::vector<double> total, decode, filt, reg, vox, obst;
  for (int round = 0; round <= options.rounds; ++round) {
    field::FieldPipeline pipeline;
    for (std::size_t i = 0; i < frames.raw.size(); ++i) {
      const auto t = Clock::now();
      const field::FrameReport r = pipeline.ProcessRaw(frames.raw[i], camera, frames.poses[i]);
      const double ms = Ms(t);
      if (round == 0) continue;  // warm-up
      total.push_back(ms);
      decode.push_back(r.times.decode_ms), filt.push_back(r.times.filter_ms),
          reg.push_back(r.times.register_ms);
      vox.push_back(r.times.voxel_ms), obst.push_back(r.times.obstacle_ms);
    }
  }
  md << "## Per-frame pipeline, 204×204 CamCube 2.0, simulated field rows (20 frames × " << options.rounds
     << " rounds, medians)\n\n| stage | ms |\n|---|---|\n";
  const std::vector<std::pair<const char*, const std::vector<double>*>> stages{
      {"decode (eq. 1–4 + back-projection)", &decode},
      {"filter (map + obstacle branches)", &filt},
      {"register (level frame)", &reg},
      {"voxel update", &vox},
      {"obstacle decision", &obst},
      {"total (thread CPU time)", &total}};
  for (const auto& [name, v] : stages) {
    md << "| " << name << " | " << Median(*v) << " |\n";
    json["pipeline_ms"][name] = Median(*v);
  }

  // 1b. The same with the register stage on ICP (frame to frame, FieldIcpDefaults).
  {
    std::vector<double> icp_total, icp_register;
    field::FieldPipelineConfig config;
    config.poses = field::PoseSource::kIcp;
    for (int round = 0; round <= options.rounds; ++round) {
      field::FieldPipeline pipeline(config);
      for (std::size_t i = 0; i < frames.raw.size(); ++i) {
        const auto t = Clock::now();
        const field::FrameReport r = pipeline.ProcessRaw(frames.raw[i], camera, frames.poses[i]);
        const double ms = Ms(t);
        if (round == 0 || i == 0) continue;  // warm-up; the first frame only anchors the chain
        icp_total.push_back(ms);
        icp_register.push_back(r.times.register_ms);
      }
    }
    md << "| register by ICP (frame to frame; wall) | " << Median(icp_register) << " |\n"
       << "| total with ICP poses (thread CPU time) | " << Median(icp_total) << " |\n";
    json["pipeline_ms"]["register_icp"] = Median(icp_register);
    json["pipeline_ms"]["total_icp"] = Median(icp_total);
  }

  // 2. Morphology on 256³.
  const voxel::BitGrid grid = MorphologyGrid();
  md << "\n## Morphology on a 256³ grid (" << grid.Count()
     << " voxels set)\n\n| kernel | operation | ms |\n|---|---|---|\n";
  for (const voxel::KernelConfig k : {voxel::KernelConfig{voxel::KernelShape::kNeighbourhood6, 1},
                                      voxel::KernelConfig{voxel::KernelShape::kNeighbourhood26, 1},
                                      voxel::KernelConfig{voxel::KernelShape::kSphere, 2}}) {
    const std::vector<std::pair<const char*, std::function<voxel::BitGrid()>>> ops{
        {"dilate", [&] { return voxel::Dilate(grid, k); }},
        {"erode", [&] { return voxel::Erode(grid, k); }},
        {"close", [&] { return voxel::Close(grid, k); }}};
    for (const auto& [name, op] : ops) {
      std::vector<double> times;
      std::size_t count = 0;
      for (int round = 0; round <= options.rounds; ++round) {
        const auto t = Clock::now();
        count += op().Count();
        if (round > 0) times.push_back(Ms(t));
      }
      md << "| " << voxel::ToString(k.shape) << (k.shape == voxel::KernelShape::kSphere ? " r2" : "") << " | "
         << name << " | " << Median(times) << " |\n";
      json["morphology_ms"][std::string(voxel::ToString(k.shape)) + "_" + name] = Median(times);
      if (count == 0) std::fprintf(stderr, "empty result\n");
    }
  }

  // 3. Voxel insertion of the same world points: Facet's sparse grid vs OctoMap.
  std::vector<Eigen::Vector3f> world;
  for (std::size_t i = 0; i < frames.clouds.size(); ++i)
    for (const auto& p : frames.clouds[i].points)
      if (p.allFinite()) world.push_back((frames.poses[i] * p.cast<double>()).cast<float>());
  std::vector<double> facet_ms, octomap_ms;
  std::size_t facet_voxels = 0, octomap_leaves = 0;
  for (int round = 0; round <= options.rounds; ++round) {
    auto t = Clock::now();
    voxel::VoxelGrid g;
    g.InsertWorld(world);
    const double f = Ms(t);
    facet_voxels = g.size();
#ifdef FACET_BENCH_WITH_OCTOMAP
    t = Clock::now();
    octomap::OcTree tree(0.05);
    for (const auto& p : world) tree.updateNode(octomap::point3d(p.x(), p.y(), p.z()), true);
    const double o = Ms(t);
    octomap_leaves = tree.getNumLeafNodes();
    if (round > 0) octomap_ms.push_back(o);
#endif
    if (round > 0) facet_ms.push_back(f);
  }
  md << "\n## Voxel insertion, " << world.size()
     << " points of 20 frames at 5 cm\n\n| method | ms | voxels |\n|---|---|---|\n"
     << "| Facet VoxelGrid::InsertWorld | " << Median(facet_ms) << " | " << facet_voxels << " |\n";
  json["insert_ms"]["facet"] = Median(facet_ms);
  if (!octomap_ms.empty()) {
    md << "| OctoMap OcTree::updateNode per point | " << Median(octomap_ms) << " | " << octomap_leaves
       << " leaves |\n";
    json["insert_ms"]["octomap"] = Median(octomap_ms);
  } else {
    md << "| OctoMap | not built (liboctomap-dev absent) | |\n";
  }
  WriteReport(options, "field", md.str(), json);
  return 0;
}

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) { return facet::bench::Run(argc, argv); }
