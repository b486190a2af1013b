// Seed 000 table II / fig. 4: segmentation time against cloud size. The SR-3000 looks at the
// three-walls scene with K×K rays per pixel (K = 1..9: 25 344 to 2 052 864 points); each cloud is
// segmented as a range image (8-neighbourhood) and as an unorganized cloud (neighbours from the
// sorted voxel grid, its build included). The unorganized path's neighbour stage is also timed
// alone against the kd-tree table it replaced (nanoflann, k + 1 nearest per point, tree build
// included), in the same process. Medians of --rounds runs; a least-squares line gives the time
// per point, R² and the residuals show whether growth is linear. Writes planes_scaling.md and
// planes_scaling.json.
//
// The FNV-1a hash of the unorganized labels and planes is printed per K, so that runs before and after a
// speed change can be compared for identical results.
//
//   facet_bench_planes_scaling [--out DIR] [--rounds N] [--min-density K] [--max-density K]
//                              [--unorganized-only]
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../report.hpp"
#include "result_hash.hpp"
#include "facet/search/kd_tree.hpp"
#include "facet/search/neighbor_table.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/sensors.hpp"
#include "facet/sensor/simulate.hpp"

namespace facet::bench {
namespace {

struct Row {
  std::uint32_t density = 0;
  std::size_t points = 0;
  double organized_ms = 0.0, unorganized_ms = 0.0;
  double unorganized_cpu_ms = 0.0;                 ///< thread CPU time of the unorganized run
  double voxel_table_ms = 0.0, kd_table_ms = 0.0;  ///< the neighbour stage alone
  double cell_mm = 0.0;                            ///< the voxel grid's cell side
  std::size_t widened = 0;                         ///< points searched beyond 3×3×3 cells
  std::size_t candidates = 0;                      ///< distances the voxel grid computed in all
  std::size_t organized_planes = 0, unorganized_planes = 0;
  std::uint64_t labels_hash = 0;  ///< FNV-1a of the unorganized labels and planes
};

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Median wall time [ms] of `rounds` runs; `cpu_ms` (if given) gets the median thread CPU time,
// which a loaded machine inflates less (the run's own work, without waiting for the core).
template <class F>
double MedianMs(int rounds, F&& f, double* cpu_ms = nullptr) {
  std::vector<double> t, c;
  for (int r = 0; r < rounds; ++r) {
    const double c0 = ThreadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    c.push_back(ThreadCpuMs() - c0);
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  if (cpu_ms) *cpu_ms = c[c.size() / 2];
  return t[t.size() / 2];
}

// The kd-tree table the unorganized path used before the voxel grid (same k, radius, self skipped).
std::size_t KdTreeTable(const PointCloud& cloud, std::size_t k, float radius) {
  return search::KNearestWithinRadiusKdTree(cloud, k, radius).neighbors.size();
}

struct Fit {
  double a = 0.0, b = 0.0, r2 = 1.0;  ///< t = a + b·n [ms, ms/point], R²
  double Residual(const Row& r, double Row::*time) const { return r.*time - (a + b * static_cast<double>(r.points)); }
};

// Least-squares line t = a + b·n (R² = 1 for exactly linear growth).
Fit LinearFit(const std::vector<Row>& rows, double Row::*time) {
  const auto m = static_cast<double>(rows.size());
  double sn = 0, st = 0, snn = 0, snt = 0, stt = 0;
  for (const Row& r : rows) {
    const auto n = static_cast<double>(r.points);
    const double t = r.*time;
    sn += n, st += t, snn += n * n, snt += n * t, stt += t * t;
  }
  const double b = (m * snt - sn * st) / (m * snn - sn * sn);
  const double a = (st - b * sn) / m;
  double ss_res = 0, ss_tot = 0;
  for (const Row& r : rows) {
    const double e = r.*time - (a + b * static_cast<double>(r.points)), d = r.*time - st / m;
    ss_res += e * e, ss_tot += d * d;
  }
  return {a, b, ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0};
}

int Main(int argc, char** argv) {
  CLI::App app("segmentation time against cloud size (seed 000 table II / fig. 4)");
  CommonOptions options;
  AddCommonOptions(app, options);
  std::uint32_t min_density = 1, max_density = 9;
  app.add_option("--min-density", min_density, "smallest K, 1..16 (default 1)")->check(CLI::Range(1, 16));
  app.add_option("--max-density", max_density, "largest K (K×K rays per pixel), 1..16 (default 9)")
      ->check(CLI::Range(1, 16));
  bool unorganized_only = false;
  app.add_flag("--unorganized-only", unorganized_only,
               "time the unorganized segmentation alone (no organized run, no separate neighbour tables)");
  CLI11_PARSE(app, argc, argv);
  const int rounds = options.rounds;
  const sensor::ThreeWallsConfig scene;
  const sensor::RayCaster caster(sensor::MakeThreeWalls(scene));
  const Pose3 pose = sensor::CameraPose(sensor::ThreeWallsPath(scene, 1)[0]);
  std::vector<Row> rows;
  for (std::uint32_t k = min_density; k <= max_density; ++k) {
    sensor::RangeCameraConfig camera = sensor::Sr3000Camera();
    camera.density = k;
    const PointCloud organized = sensor::SimulateRangeCamera(caster, camera, pose, 1);
    PointCloud unorganized = organized;
    unorganized.width = static_cast<std::uint32_t>(unorganized.size());
    unorganized.height = 1;
    unorganized.intrinsics.reset();
    Row row;
    row.density = k;
    row.points = organized.size();
    SegmentationResult r;
    if (!unorganized_only) {
      row.organized_ms = MedianMs(rounds, [&] { r = GrowRegionsOrganized(organized); });
      row.organized_planes = r.planes.size();
    }
    row.unorganized_ms = MedianMs(rounds, [&] { r = GrowRegionsUnorganized(unorganized); }, &row.unorganized_cpu_ms);
    row.unorganized_planes = r.planes.size();
    row.labels_hash = SegmentationHash(r, false);
    if (unorganized_only) {
      std::fprintf(stderr, "K=%u %zu points: unorganized %.1f ms (CPU %.1f ms, %zu planes, labels %016llx)\n",
                   k, row.points, row.unorganized_ms, row.unorganized_cpu_ms, row.unorganized_planes,
                   static_cast<unsigned long long>(row.labels_hash));
      rows.push_back(row);
      continue;
    }
    const GrowConfig grow;
    search::NeighborTableConfig table;
    table.k = grow.max_neighbors;
    table.radius_m = static_cast<float>(grow.thresholds.delta_m);
    search::NeighborTable built;
    row.voxel_table_ms = MedianMs(rounds, [&] { built = KNearestWithinRadius(unorganized, table); });
    row.cell_mm = 1e3 * built.cell_size_m;
    row.widened = built.widened;
    row.candidates = built.candidates;
    std::size_t sink = 0;
    row.kd_table_ms = MedianMs(rounds, [&] { sink += KdTreeTable(unorganized, table.k, table.radius_m); });
    std::fprintf(stderr,
                 "K=%u %zu points: organized %.1f ms (%zu planes), unorganized %.1f ms (CPU %.1f ms, %zu "
                 "planes); neighbours: "
                 "voxel grid %.1f ms (cells %.2f mm, %zu widened, %.1f candidates per point), kd-tree %.1f ms (%zu), labels %016llx\n",
                 k, row.points, row.organized_ms, row.organized_planes, row.unorganized_ms,
                 row.unorganized_cpu_ms, row.unorganized_planes, row.voxel_table_ms, row.cell_mm, row.widened,
                 static_cast<double>(row.candidates) / static_cast<double>(row.points), row.kd_table_ms, sink, static_cast<unsigned long long>(row.labels_hash));
    rows.push_back(row);
  }
  const Fit org = LinearFit(rows, &Row::organized_ms);
  const Fit unorg = LinearFit(rows, &Row::unorganized_ms);
  const Fit cpu = LinearFit(rows, &Row::unorganized_cpu_ms);
  std::ostringstream md;
  md << "| K | points | organized ms | planes | unorganized ms (voxel grid included) | residual ms | CPU ms | "
        "residual ms | planes | neighbours: voxel grid ms | kd-tree ms | ratio |\n"
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  nlohmann::json json;
  for (const Row& r : rows) {
    char line[320];
    std::snprintf(line, sizeof line, "| %u | %zu | %.1f | %zu | %.1f | %+.1f | %.1f | %+.1f | %zu | %.1f | %.1f | %.2f |\n",
                  r.density, r.points, r.organized_ms, r.organized_planes, r.unorganized_ms,
                  unorg.Residual(r, &Row::unorganized_ms), r.unorganized_cpu_ms, cpu.Residual(r, &Row::unorganized_cpu_ms),
                  r.unorganized_planes, r.voxel_table_ms, r.kd_table_ms, r.kd_table_ms / r.voxel_table_ms);
    md << line;
    json["rows"].push_back({{"density", r.density},
                            {"points", r.points},
                            {"organized_ms", r.organized_ms},
                            {"organized_planes", r.organized_planes},
                            {"unorganized_ms", r.unorganized_ms},
                            {"unorganized_planes", r.unorganized_planes},
                            {"unorganized_cpu_ms", r.unorganized_cpu_ms},
                            {"voxel_table_ms", r.voxel_table_ms},
                            {"kd_table_ms", r.kd_table_ms},
                            {"labels_fnv1a", r.labels_hash}});
  }
  char fit[768];
  std::snprintf(fit, sizeof fit,
                "\nLeast-squares line t = a + b·n: organized b = %.1f ns/point, a = %.1f ms (R² = %.4f), "
                "unorganized b = %.1f ns/point, a = %.1f ms (R² = %.4f), its CPU time b = %.1f ns/point, "
                "a = %.1f ms (R² = %.4f); residual: time minus its line.\n",
                1e6 * org.b, org.a, org.r2, 1e6 * unorg.b, unorg.a, unorg.r2, 1e6 * cpu.b, cpu.a, cpu.r2);
  md << fit;
  json["organized_ns_per_point"] = 1e6 * org.b;
  json["organized_r2"] = org.r2;
  json["unorganized_ns_per_point"] = 1e6 * unorg.b;
  json["unorganized_intercept_ms"] = unorg.a;
  json["unorganized_r2"] = unorg.r2;
  json["unorganized_cpu_ns_per_point"] = 1e6 * cpu.b;
  json["unorganized_cpu_r2"] = cpu.r2;
  WriteReport(options, "planes_scaling", md.str(), json);
  return 0;
}

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) { return facet::bench::Main(argc, argv); }
