// The cell grower alone on the planes benchmark's frames, with a warm workspace (its steady
// state): per frame the median wall and thread-CPU time of one call, an FNV-1a hash of the labels
// and the planes (so that runs before and after a speed change can be compared for identical
// results) and, on frames with ground truth, each truth plane's best overlap (min of both ways).
// Run it pinned to one core (`taskset -c 1`).
//
//   facet_bench_cells [--rounds N] [--calls N] [--only SUBSTRING] [--noise-aware] [--no-real]
//                     [--cell-size PX]   (GrowConfig::grow_cell_size_px; 0: from the frame, cell_growing.hpp)
//
// For instruction counts, one warm-up call is made outside `MeasuredCall`; collect only that:
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*MeasuredCall*'
//            facet_bench_cells --rounds 1 --calls 1 --only SR-3000
#include <time.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "facet/segmentation/cell_growing.hpp"
#include "frames.hpp"
#include "result_hash.hpp"

namespace facet::bench {
namespace {

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// Best overlap min(|A∩B|/|A|, |A∩B|/|B|) of each truth plane of at least min_points points.
std::vector<std::pair<std::uint32_t, double>> BestOverlaps(const BenchFrame& f,
                                                           const std::vector<std::uint32_t>& labels) {
  std::map<std::uint32_t, std::size_t> truth_n, pred_n;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> both;
  for (std::size_t i = 0; i < labels.size() && i < f.truth.size(); ++i) {
    if (!f.cloud.IsValid(i)) continue;
    const std::uint32_t t = f.truth[i], l = labels[i];
    if (t != 0) ++truth_n[t];
    if (l != 0) ++pred_n[l];
    if (t != 0 && l != 0) ++both[{t, l}];
  }
  std::vector<std::pair<std::uint32_t, double>> out;
  for (const auto& [t, n] : truth_n) {
    if (n < f.min_truth_points) continue;
    double best = 0.0;
    for (const auto& [tl, k] : both)
      if (tl.first == t)
        best = std::max(best, std::min(static_cast<double>(k) / static_cast<double>(n),
                                       static_cast<double>(k) / static_cast<double>(pred_n[tl.second])));
    out.emplace_back(t, best);
  }
  return out;
}

}  // namespace

// Not inlined: callgrind collects this call alone (see the file comment).
[[gnu::noinline]] void MeasuredCall(const PointCloud& cloud, const GrowConfig& config,
                                    CellGrowWorkspace& workspace, SegmentationResult& result) {
  GrowRegionsCells(cloud, config, workspace, result);
}

}  // namespace facet::bench

int main(int argc, char** argv) {
  using namespace facet;
  int rounds = 7, calls = 15;
  std::uint32_t cell_size = 0;
  bool noise_aware = false, real = true;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--rounds" && i + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--calls" && i + 1 < argc) {
      calls = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--cell-size" && i + 1 < argc) {
      cell_size = static_cast<std::uint32_t>(std::atoi(argv[++i]));
    } else if (a == "--noise-aware") {
      noise_aware = true;
    } else if (a == "--no-real") {
      real = false;
    } else {
      std::fprintf(stderr, "facet_bench_cells: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<bench::BenchFrame> frames = bench::LoadFrames(FACET_SHARED_DATA_DIR, real);
  for (const bench::BenchFrame& f : frames) {
    if (!only.empty() && f.name.find(only) == std::string::npos) continue;
    if (f.cloud.height <= 1) continue;
    GrowConfig config;
    config.grow_cells = true;
    config.grow_cell_size_px = cell_size;
    if (noise_aware) {
      config.thresholds.noise_aware = true;
      config.thresholds.noise = f.sensor == "kinect"  ? RangeNoiseModel::Kinect()
                                : f.sensor == "laser" ? RangeNoiseModel::Laser()
                                                      : RangeNoiseModel::TimeOfFlight();
    }
    CellGrowWorkspace workspace;
    SegmentationResult result;
    GrowRegionsCells(f.cloud, config, workspace, result);  // warm-up: sizes the workspace
    std::vector<double> wall, cpu;
    for (int r = 0; r < rounds; ++r) {
      for (int c = 0; c < calls; ++c) {
        const double c0 = bench::ThreadCpuMs();
        const auto t0 = std::chrono::steady_clock::now();
        bench::MeasuredCall(f.cloud, config, workspace, result);
        const auto t1 = std::chrono::steady_clock::now();
        cpu.push_back(bench::ThreadCpuMs() - c0);
        wall.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
    }
    std::printf("%-30s wall %.3f ms cpu %.3f ms planes %zu unexplained %zu hash %016llx\n", f.name.c_str(),
                bench::Median(wall), bench::Median(cpu), result.planes.size(), result.unexplained_count,
                static_cast<unsigned long long>(bench::SegmentationHash(result, true)));
    if (!f.truth.empty()) {
      std::printf("  overlaps:");
      for (const auto& [t, o] : bench::BestOverlaps(f, result.labels)) std::printf(" %u:%.3f", t, o);
      std::printf("\n");
    }
  }
  return 0;
}
