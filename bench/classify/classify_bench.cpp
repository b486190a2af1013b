// Scale selection + saliency features (seed 002 eq. 18/20/21) on Oakland 3-D files, points per
// second on one thread: the grid fast path (GridSelectScales) and the exact kd-tree path
// (SelectScales) against PCL 1.13's NormalEstimation at a fixed k on the same cloud (every
// structure's build included: grids, kd-trees, the exact path's neighbour index). Also the multi-joint neighbourhoods (radii
// 0.1…2 m), grid against exact, the exact one on every 50th point only (it is slow). Rounds
// interleaved, medians. Pin it for stable numbers:
//   taskset -c 0 facet_bench_classify [--out DIR] [--rounds N] [--k 15] [--only PART] [--file NAME]
//     [--warm-start]
// --only grid|grid2|exact|joint|pcl runs one column (for callgrind: the others read 0).
// --warm-start: the exact scale selection with ScaleSelectionConfig::warm_start (the grid
// path ignores it).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "../report.hpp"
#include "facet/classify/features.hpp"
#include "facet/classify/grid_scales.hpp"
#include "facet/classify/scale_selection.hpp"
#include "facet/io/text_formats.hpp"

#ifdef FACET_BENCH_WITH_PCL
#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#endif

namespace facet::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// 0 when the column was not run (--only).
double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Checksum(const classify::ScaleSelectionResult& r) {
  double sum = 0.0;
  for (const auto& p : r.points)
    if (classify::HasEigenvalues(p.status))
      sum += classify::SaliencyFeatures(p.eigenvalues, classify::FeatureNormalization::kSum)(1);
  return sum;
}

/// Points per second, 0 for a column not run.
long Rate(double points, double seconds) { return seconds > 0 ? static_cast<long>(points / seconds) : 0; }

std::vector<std::size_t> EveryNth(std::size_t n, std::size_t step) {
  std::vector<std::size_t> q;
  for (std::size_t i = 0; i < n; i += step) q.push_back(i);
  return q;
}

/// Scale selection and features of every point, its neighbour index's build included; returns a checksum.
double FacetAdaptive(const PointCloud& cloud, const classify::ScaleSelectionConfig& config) {
  return Checksum(classify::SelectScales(cloud, config));
}

/// The same on grid moments (grid builds included), cubes of `cells`³ cells.
double FacetGridAdaptive(const PointCloud& cloud, const classify::ScaleSelectionConfig& config, int cells) {
  classify::GridScaleConfig grid;
  grid.cells_per_side = cells;
  return Checksum(classify::GridSelectScales(cloud, EveryNth(cloud.size(), 1), config, grid));
}

const std::vector<double> kJointRadii = {0.1, 0.2, 0.4, 0.8, 1.4, 2.0};

/// The multi-joint neighbourhoods (features at six radii) of `queries`, exact or on the grid.
double FacetMultiRadius(const PointCloud& cloud, const std::vector<std::size_t>& queries, bool grid) {
  double sum = 0.0;
  if (grid) {
    for (const auto& r : classify::GridMultiRadiusScales(cloud, queries, kJointRadii, {}, {})) sum += Checksum(r);
  } else {
    const search::KdTree tree(cloud);
    for (const auto& r : classify::MultiRadiusScales(cloud, tree, queries, kJointRadii, {})) sum += Checksum(r);
  }
  return sum;
}

#ifdef FACET_BENCH_WITH_PCL
double PclNormals(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, int k) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setKSearch(k);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  return normals.empty() ? 0.0 : static_cast<double>(normals[0].curvature);
}
#endif

}  // namespace
}  // namespace facet::bench

int main(int argc, char** argv) {
  using namespace facet;
  using namespace facet::bench;
  CLI::App app{"scale selection + features vs PCL NormalEstimation"};
  CommonOptions common;
  int k = 15;
  AddCommonOptions(app, common);
  app.add_option("--k", k, "PCL's fixed neighbourhood (the paper's k0)");
  std::string only = "all", only_file;
  app.add_option("--only", only, "one column: grid, grid2, exact, joint or pcl (default all)")
      ->check(CLI::IsMember({"all", "grid", "grid2", "exact", "joint", "pcl"}));
  app.add_option("--file", only_file, "one Oakland file (default: part2_ac and part2_ai)");
  bool warm_start = false;
  app.add_flag("--warm-start", warm_start,
               "ScaleSelectionConfig::warm_start (default: the paper's cold start)");
  CLI11_PARSE(app, argc, argv);
  const std::filesystem::path dir =
      std::filesystem::path(FACET_SHARED_DATA_DIR) / "oakland-3d-cvpr09/Data/cmu_oakland_data";
  nlohmann::json json = nlohmann::json::array();
  std::ostringstream md;
  md << "| file | points | grid 4³ scale selection + features [pts/s] | grid 2³ [pts/s] | exact (kd-tree) [pts/s] "
        "| mean k exact | PCL NormalEstimation k=" << k << " [pts/s] | grid 4³ / PCL time | grid 2³ / PCL time "
        "| exact / PCL time | multi-joint grid 4³ [pts/s] | multi-joint exact [pts/s] |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const char* name : {"oakland_part2_ac.xyz_label_conf", "oakland_part2_ai.xyz_label_conf"}) {
    if (!std::filesystem::exists(dir / name) || (!only_file.empty() && only_file != name)) continue;
    const auto run = [&](const char* part) { return only == "all" || only == part; };
    const PointCloud cloud = io::ReadOakland(dir / name);
    classify::ScaleSelectionConfig config;
    config.assumed_range_m = 10.0;
    config.warm_start = warm_start;
    double mean_k = 0.0;
    if (run("exact")) {
      for (const auto& p : classify::SelectScales(cloud, config).points) mean_k += p.k;
      mean_k /= static_cast<double>(cloud.size());
    }
#ifdef FACET_BENCH_WITH_PCL
    pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& p : cloud.points) pcl_cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
#endif
    std::vector<double> facet_s, grid_s, grid2_s, pcl_s, joint_grid_s, joint_exact_s;
    double sink = 0.0;
    const std::vector<std::size_t> all = EveryNth(cloud.size(), 1), sparse = EveryNth(cloud.size(), 50);
    for (int round = 0; round <= common.rounds; ++round) {  // round 0 warms up
      auto t = Clock::now();
      if (run("exact")) {
        sink += FacetAdaptive(cloud, config);
        if (round > 0) facet_s.push_back(Seconds(t));
      }
      t = Clock::now();
      if (run("grid")) {
        sink += FacetGridAdaptive(cloud, config, classify::GridScaleConfig{}.cells_per_side);
        if (round > 0) grid_s.push_back(Seconds(t));
      }
      t = Clock::now();
      if (run("grid2")) {
        sink += FacetGridAdaptive(cloud, config, 2);
        if (round > 0) grid2_s.push_back(Seconds(t));
      }
      t = Clock::now();
      if (run("joint")) {
        sink += FacetMultiRadius(cloud, all, true);
        if (round > 0) joint_grid_s.push_back(Seconds(t));
        t = Clock::now();
        sink += FacetMultiRadius(cloud, sparse, false);
        if (round > 0) joint_exact_s.push_back(Seconds(t));
      }
#ifdef FACET_BENCH_WITH_PCL
      t = Clock::now();
      if (run("pcl")) {
        sink += PclNormals(pcl_cloud, k);
        if (round > 0) pcl_s.push_back(Seconds(t));
      }
#endif
    }
    const double n = static_cast<double>(cloud.size());
    const double f = Median(facet_s), g = Median(grid_s), g2 = Median(grid2_s);
    const double jg = Median(joint_grid_s), je = Median(joint_exact_s);
    const double p = pcl_s.empty() ? 0.0 : Median(pcl_s);
    md << "| " << name << " | " << cloud.size() << " | " << Rate(n, g) << " | "
       << Rate(n, g2) << " | " << Rate(n, f) << " | " << mean_k << " | "
       << (p > 0 ? std::to_string(Rate(n, p)) : "PCL absent") << " | "
       << (p > 0 ? std::to_string(g / p) : "-") << " | " << (p > 0 ? std::to_string(g2 / p) : "-") << " | "
       << (p > 0 ? std::to_string(f / p) : "-") << " | "
       << Rate(n, jg) << " | " << Rate(static_cast<double>(sparse.size()), je)
       << " |\n";
    json.push_back({{"file", name},
                    {"points", cloud.size()},
                    {"facet_s", f},
                    {"grid_s", g},
                    {"grid2_s", g2},
                    {"joint_grid_s", jg},
                    {"joint_exact_sparse_s", je},
                    {"joint_exact_queries", sparse.size()},
                    {"pcl_s", p},
                    {"mean_k", mean_k},
                    {"checksum", sink}});
  }
  WriteReport(common, "classify", md.str(), {{"rows", json}});
  return 0;
}
