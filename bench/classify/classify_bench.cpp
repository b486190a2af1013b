// Scale selection + saliency features (seed 002 eq. 18/20/21) on Oakland 3-D files, points per
// second on one thread, against PCL 1.13's NormalEstimation at a fixed k on the same cloud (its
// kd-tree build included, as Facet's is). Rounds interleaved, medians. Pin it for stable numbers:
//   taskset -c 0 facet_bench_classify [--out DIR] [--rounds N] [--k 15]
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>

#include "../report.hpp"
#include "facet/classify/features.hpp"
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

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Scale selection and features of every point, tree build included; returns a checksum.
double FacetAdaptive(const PointCloud& cloud, const classify::ScaleSelectionConfig& config) {
  const search::KdTree tree(cloud);
  const auto r = classify::SelectScales(cloud, tree, config);
  double sum = 0.0;
  for (const auto& p : r.points)
    if (classify::HasEigenvalues(p.status))
      sum += classify::SaliencyFeatures(p.eigenvalues, classify::FeatureNormalization::kSum)(1);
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
  CLI11_PARSE(app, argc, argv);
  const std::filesystem::path dir =
      std::filesystem::path(FACET_SHARED_DATA_DIR) / "oakland-3d-cvpr09/Data/cmu_oakland_data";
  nlohmann::json json = nlohmann::json::array();
  std::ostringstream md;
  md << "| file | points | Facet scale selection + features [pts/s] | mean k | PCL NormalEstimation k=" << k
     << " [pts/s] | Facet / PCL time |\n|---|---|---|---|---|---|\n";
  for (const char* name : {"oakland_part2_ac.xyz_label_conf", "oakland_part2_ai.xyz_label_conf"}) {
    if (!std::filesystem::exists(dir / name)) continue;
    const PointCloud cloud = io::ReadOakland(dir / name);
    classify::ScaleSelectionConfig config;
    config.assumed_range_m = 10.0;
    const search::KdTree tree(cloud);
    double mean_k = 0.0;
    for (const auto& p : classify::SelectScales(cloud, tree, config).points) mean_k += p.k;
    mean_k /= static_cast<double>(cloud.size());
#ifdef FACET_BENCH_WITH_PCL
    pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& p : cloud.points) pcl_cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
#endif
    std::vector<double> facet_s, pcl_s;
    double sink = 0.0;
    for (int round = 0; round <= common.rounds; ++round) {  // round 0 warms up
      auto t = Clock::now();
      sink += FacetAdaptive(cloud, config);
      if (round > 0) facet_s.push_back(Seconds(t));
#ifdef FACET_BENCH_WITH_PCL
      t = Clock::now();
      sink += PclNormals(pcl_cloud, k);
      if (round > 0) pcl_s.push_back(Seconds(t));
#endif
    }
    const double n = static_cast<double>(cloud.size());
    const double f = Median(facet_s);
    const double p = pcl_s.empty() ? 0.0 : Median(pcl_s);
    md << "| " << name << " | " << cloud.size() << " | " << static_cast<long>(n / f) << " | " << mean_k
       << " | " << (p > 0 ? std::to_string(static_cast<long>(n / p)) : "PCL absent") << " | "
       << (p > 0 ? std::to_string(f / p) : "-") << " |\n";
    json.push_back({{"file", name},
                    {"points", cloud.size()},
                    {"facet_s", f},
                    {"pcl_s", p},
                    {"mean_k", mean_k},
                    {"checksum", sink}});
  }
  WriteReport(common, "classify", md.str(), {{"rows", json}});
  return 0;
}
