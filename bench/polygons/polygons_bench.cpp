// The polygons benchmark: Facet's outlines + triangulation of every plane of a frame against PCL
// 1.13's ConcaveHull (2D, on the region's points projected onto its plane) on the same regions, in
// one process, rounds interleaved, medians. Also counts PCL rings that are not simple (a ring that
// touches or crosses itself: PCL issue 1457) with Facet's validity check. Run pinned to one core.
// Writes polygons.md and polygons.json.
//
//   facet_bench_polygons [--out DIR] [--rounds N] [--alpha M] [--only NAME] [--no-peer] [--simplify-px PX]
//                        [--model-stats] [--threads N,M,...]
//
// --threads (default 1,2): the thread counts (OutlineConfig::threads and ModelMeshConfig::threads)
// Facet runs with, one after the other in every round (interleaved); the first is the table's
// "outlines+triangles" column, each gets its wall time, and every output hash must be the same
// (the bench exits with 1 otherwise). Thread CPU is the calling thread's; process CPU is every
// thread's (what the parallel run costs in all).
//
// --model-stats also prints, per frame (after the timed rounds, untimed), the model's total polygon
// area, compression rate and point-to-model distances (ComputeModelStatistics): what a change of
// the outlines costs in model quality.
//
// Facet's time is split in two, both reported: "outlines+triangles" (ExtractOutlines given the
// regions' statistics, with the segmentation's σ(r) for the outlines' tolerance, then
// BuildModelMesh) and "region statistics" (ComputeRegionStatistics: the per-point pass for each
// region's point count and RMS plane distance, which the model statistics report and the grid
// method's tolerance uses; the segmentation has them too).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../planes/frames.hpp"
#include "../report.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/outline.hpp"
#include "facet/segmentation/region_growing.hpp"

#ifdef FACET_BENCH_WITH_PCL
#include <pcl/filters/project_inliers.h>
#include <pcl/point_types.h>
#include <pcl/surface/concave_hull.h>
#endif

namespace facet::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// This thread's CPU time [ms]: unlike the wall time, not inflated when another process shares the
// core (a time slice of a few ms lands inside a call of a few ms in most rounds on a loaded machine).
double CpuMs(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}
double ThreadCpuMs() { return CpuMs(CLOCK_THREAD_CPUTIME_ID); }
double ProcessCpuMs() { return CpuMs(CLOCK_PROCESS_CPUTIME_ID); }

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Region {
  std::uint32_t id = 0;
  Plane plane;
  std::vector<Eigen::Vector3f> points;
};

std::vector<Region> Regions(const PointCloud& cloud, const SegmentationResult& seg) {
  std::vector<Region> regions(seg.planes.size());
  for (std::size_t k = 0; k < regions.size(); ++k) {
    regions[k].id = static_cast<std::uint32_t>(k + 1);
    regions[k].plane = seg.planes[k].plane;
  }
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (seg.labels[i] != 0) regions[seg.labels[i] - 1].points.push_back(cloud.points[i]);
  return regions;
}

// FNV-1a over the bits of every output vertex and triangle: equal hashes show that two builds
// give the same polygons and mesh, not merely the same counts.
std::uint64_t OutputHash(const std::vector<polygon::PlanarPolygon>& polygons, const TriangleMesh& mesh) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  auto ring = [&](const polygon::Ring2& r) {
    for (const Eigen::Vector2d& p : r) mix(p.data(), 2 * sizeof(double));
  };
  for (const auto& p : polygons) {
    mix(&p.plane_id, sizeof p.plane_id);
    ring(p.polygon.outer);
    for (const auto& hole : p.polygon.holes) ring(hole);
  }
  for (const auto& t : mesh.triangles) mix(t.data(), sizeof t);
  return h;
}

struct PclResult {
  double ms = 0.0;
  std::size_t rings = 0, invalid_rings = 0, vertices = 0;
};

#ifdef FACET_BENCH_WITH_PCL
// ConcaveHull of each region on its plane (projection included in the time, as PCL's tutorial
// does it), timed per region and summed.
PclResult PclConcaveHulls(const std::vector<Region>& regions, double alpha) {
  PclResult out;
  for (const Region& r : regions) {
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& p : r.points) cloud->points.emplace_back(p.x(), p.y(), p.z());
    cloud->width = static_cast<std::uint32_t>(cloud->size());
    cloud->height = 1;
    auto coefficients = std::make_shared<pcl::ModelCoefficients>();
    coefficients->values = {static_cast<float>(r.plane.normal.x()), static_cast<float>(r.plane.normal.y()),
                            static_cast<float>(r.plane.normal.z()), static_cast<float>(r.plane.d)};
    const auto t0 = Clock::now();
    pcl::PointCloud<pcl::PointXYZ> projected, hull;
    pcl::ProjectInliers<pcl::PointXYZ> project;
    project.setModelType(pcl::SACMODEL_PLANE);
    project.setInputCloud(cloud);
    project.setModelCoefficients(coefficients);
    project.filter(projected);
    pcl::ConcaveHull<pcl::PointXYZ> concave;
    concave.setInputCloud(projected.makeShared());
    concave.setAlpha(alpha);
    concave.setDimension(2);
    std::vector<pcl::Vertices> rings;
    concave.reconstruct(hull, rings);
    out.ms += Ms(t0, Clock::now());
    const polygon::PlaneFrame frame = polygon::PlaneFrame::Of(r.plane);
    for (const pcl::Vertices& ring : rings) {
      polygon::Polygon2 poly;
      for (std::uint32_t v : ring.vertices) poly.outer.push_back(frame.ToPlane(hull.points[v].getVector3fMap().cast<double>()));
      if (poly.outer.size() > 1 && poly.outer.front() == poly.outer.back()) poly.outer.pop_back();
      if (polygon::SignedArea(poly.outer) < 0) std::reverse(poly.outer.begin(), poly.outer.end());
      ++out.rings;
      out.vertices += poly.outer.size();
      if (!polygon::IsValid(poly)) ++out.invalid_rings;
    }
  }
  return out;
}
#endif

int Main(int argc, char** argv) {
  CLI::App app("Facet's outlines and triangles against PCL's ConcaveHull on the same regions");
  CommonOptions options;
  options.rounds = 3;
  AddCommonOptions(app, options);
  double alpha = 0.1;
  app.add_option("--alpha", alpha, "PCL ConcaveHull alpha [m] (default 0.1)")->check(CLI::PositiveNumber);
  std::string only;
  app.add_option("--only", only, "run only the frames whose name contains this");
  double fixed_px = -1.0;
  app.add_option("--simplify-px", fixed_px, "a fixed outline tolerance [px] instead of the sensor model's");
  bool no_peer = false;
  app.add_flag("--no-peer", no_peer, "skip PCL (profiling Facet alone)");
  bool model_stats = false;
  app.add_flag("--model-stats", model_stats,
               "also print each frame's model area, compression and point-to-model error");
  std::vector<int> thread_counts{1, 2};
  app.add_option("--threads", thread_counts,
                 "Facet's thread counts, interleaved in every round (0: TBB's default)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  const int rounds = options.rounds;
  bool hashes_agree = true;
  std::ostringstream md;
  md << "| frame | planes | points in planes | Facet outlines+triangles ms | Facet region statistics ms | polygons | vertices | triangles |"
        " PCL ConcaveHull ms (α = " << alpha << " m) | PCL rings | PCL rings not simple | PCL ÷ Facet (both parts) |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  nlohmann::json json = nlohmann::json::array();
  for (BenchFrame& frame : LoadFrames(FACET_SHARED_DATA_DIR, true)) {
    if (!frame.cloud.organized() || frame.sensor == "laser") continue;
    if (!only.empty() && frame.name.find(only) == std::string::npos) continue;
    GrowConfig config;
    config.thresholds.noise_aware = true;
    config.thresholds.noise = frame.sensor == "kinect" ? RangeNoiseModel::Kinect() : RangeNoiseModel::TimeOfFlight();
    const SegmentationResult seg = GrowRegionsOrganized(frame.cloud, config);
    polygon::OutlineConfig outline;  // the outlines' τ from the same σ(r) as the segmentation's
    outline.noise = config.thresholds.noise;
    if (fixed_px >= 0.0) {
      outline.noise_tolerance = false;
      outline.simplify_pixels = fixed_px;
    }
    std::vector<Plane> planes;
    for (const SegmentedPlane& p : seg.planes) planes.push_back(p.plane);
    const std::vector<Region> regions = Regions(frame.cloud, seg);
    std::size_t points = 0;
    for (const Region& r : regions) points += r.points.size();
    std::vector<double> facet_ms, facet_cpu_ms, stats_ms, pcl_ms;
    const std::size_t nt = thread_counts.size();
    std::vector<std::vector<double>> wall_by(nt), cpu_by(nt), process_by(nt);
    std::vector<std::uint64_t> hash_by(nt, 0);
    std::size_t polygons = 0, vertices = 0, triangles = 0;
    double tau_min = 0.0, tau_max = 0.0;  // [px] the regions' outline tolerances
    std::uint64_t hash = 0;
    PclResult pcl;
    for (int round = 0; round <= rounds; ++round) {
      const auto ts = Clock::now();
      const polygon::RegionStatistics stats = polygon::ComputeRegionStatistics(frame.cloud, seg.labels, planes);
      const auto t_stats = Clock::now();
      for (std::size_t ti = nt; ti-- > 1;) {  // the other thread counts first, the table's last
        outline.threads = thread_counts[ti];
        polygon::ModelMeshConfig mesh_config;
        mesh_config.threads = thread_counts[ti];
        const auto w0 = Clock::now();
        const double c0 = ThreadCpuMs(), p0 = ProcessCpuMs();
        const polygon::OutlineResult o =
            polygon::ExtractOutlines(frame.cloud, seg.labels, planes, stats, outline);
        const auto a = o.AllPolygons();
        const TriangleMesh m = polygon::BuildModelMesh(a, mesh_config);
        const double w = Ms(w0, Clock::now()), c = ThreadCpuMs() - c0, pc = ProcessCpuMs() - p0;
        hash_by[ti] = OutputHash(a, m);
        if (round > 0) {
          wall_by[ti].push_back(w);
          cpu_by[ti].push_back(c);
          process_by[ti].push_back(pc);
        }
      }
      outline.threads = thread_counts[0];
      polygon::ModelMeshConfig mesh_config;
      mesh_config.threads = thread_counts[0];
      const auto t0 = Clock::now();
      const double c0 = ThreadCpuMs(), p0 = ProcessCpuMs();
      const polygon::OutlineResult outlines = polygon::ExtractOutlines(frame.cloud, seg.labels, planes, stats, outline);
      const auto all = outlines.AllPolygons();
      const TriangleMesh mesh = polygon::BuildModelMesh(all, mesh_config);
      const double t = Ms(t0, Clock::now());
      const double cpu = ThreadCpuMs() - c0, process_cpu = ProcessCpuMs() - p0;
      polygons = all.size();
      vertices = 0;
      for (const auto& p : all) {
        vertices += p.polygon.outer.size();
        for (const auto& h : p.polygon.holes) vertices += h.size();
      }
      triangles = mesh.triangles.size();
      hash = OutputHash(all, mesh);
      hash_by[0] = hash;
      tau_min = 1e300;
      tau_max = 0.0;
      for (const auto& r : outlines.regions)
        if (!r.polygons.empty()) {
          tau_min = std::min(tau_min, r.tolerance);
          tau_max = std::max(tau_max, r.tolerance);
        }
#ifdef FACET_BENCH_WITH_PCL
      if (!no_peer) {
        pcl = PclConcaveHulls(regions, alpha);
        if (round > 0) pcl_ms.push_back(pcl.ms);
      }
#endif
      if (round > 0) {
        facet_ms.push_back(t);
        facet_cpu_ms.push_back(cpu);
        stats_ms.push_back(Ms(ts, t_stats));
        wall_by[0].push_back(t);
        cpu_by[0].push_back(cpu);
        process_by[0].push_back(process_cpu);
      }
    }
    if (model_stats) {
      const polygon::OutlineResult outlines =
          polygon::ExtractOutlines(frame.cloud, seg.labels, planes, outline);
      const auto all = outlines.AllPolygons();
      const TriangleMesh mesh = polygon::BuildModelMesh(all);
      const polygon::ModelStatistics m = polygon::ComputeModelStatistics(frame.cloud, seg.labels, all, mesh);
      double area = 0.0;
      for (const auto& p : all) area += polygon::Area(p.polygon);
      std::fprintf(stderr,
                   "  model: area %.4f m2, polygons %zu, vertices %zu, triangles %zu, compression %.4f, "
                   "modelled points %zu, point-to-model mean %.2f mm, rms %.2f mm, max %.1f mm\n",
                   area, m.polygons, m.vertices, m.triangles, m.compression_rate, m.modelled_points,
                   1e3 * m.mean_distance_m, 1e3 * m.rms_distance_m, 1e3 * m.max_distance_m);
    }
    const double f = Median(facet_ms), f_cpu = Median(facet_cpu_ms), st = Median(stats_ms);
    const double p = Median(pcl_ms);
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %zu | %zu | %.2f | %.2f | %zu | %zu | %zu | %.1f | %zu | %zu | %.0f |\n",
                  frame.name.c_str(), seg.planes.size(), points, f, st, polygons, vertices, triangles, p, pcl.rings,
                  pcl.invalid_rings, f + st > 0 ? p / (f + st) : 0.0);
    md << line;
    std::fputs(line, stderr);
    std::fprintf(stderr,
                 "  outline tolerance %.2f-%.2f px, output hash %016llx, outlines+triangles thread CPU %.2f ms\n",
                 tau_min, tau_max, static_cast<unsigned long long>(hash), f_cpu);
    nlohmann::json by_threads = nlohmann::json::array();
    for (std::size_t ti = 0; ti < nt; ++ti) {
      const bool same = hash_by[ti] == hash;
      hashes_agree = hashes_agree && same;
      std::fprintf(stderr,
                   "  threads %d: wall %.3f ms, thread CPU %.3f ms, process CPU %.3f ms, hash %016llx%s\n",
                   thread_counts[ti], Median(wall_by[ti]), Median(cpu_by[ti]), Median(process_by[ti]),
                   static_cast<unsigned long long>(hash_by[ti]), same ? "" : "  DIFFERS");
      char hex[17];
      std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash_by[ti]));
      by_threads.push_back({{"threads", thread_counts[ti]},
                            {"wall_ms", Median(wall_by[ti])},
                            {"thread_cpu_ms", Median(cpu_by[ti])},
                            {"process_cpu_ms", Median(process_by[ti])},
                            {"output_hash", hex}});
    }
    json.push_back({{"frame", frame.name},
                    {"planes", seg.planes.size()},
                    {"points", points},
                    {"facet_ms", f},
                    {"facet_thread_cpu_ms", f_cpu},
                    {"facet_region_statistics_ms", st},
                    {"polygons", polygons},
                    {"vertices", vertices},
                    {"triangles", triangles},
                    {"tolerance_px_min", tau_min},
                    {"tolerance_px_max", tau_max},
                    {"pcl_concave_hull_ms", p},
                    {"pcl_rings", pcl.rings},
                    {"pcl_rings_not_simple", pcl.invalid_rings},
                    {"alpha_m", alpha},
                    {"facet_by_threads", by_threads}});
  }
  WriteReport(options, "polygons", md.str(), json);
  if (!hashes_agree) std::fputs("output hashes differ between thread counts\n", stderr);
  return hashes_agree ? 0 : 1;
}

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) { return facet::bench::Main(argc, argv); }
