// PCL 1.13 peers: OrganizedMultiPlaneSegmentation with its IntegralImageNormalEstimation (timed
// together), RegionGrowing with kd-tree normals, and iterative RANSAC (SACSegmentation). The
// parameters are those of PCL's own tutorials and demos; the conversion of Facet's cloud into
// pcl::PointCloud is not timed.
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/region_growing.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <chrono>

#include "method.hpp"

namespace facet::bench {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const PointCloud& c, bool keep_organized) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (keep_organized) {
    out->width = c.width;
    out->height = c.height;
    out->is_dense = false;
    out->points.resize(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) out->points[i].getVector3fMap() = c.points[i];
  } else {
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c.IsValid(i)) out->points.emplace_back(c.points[i].x(), c.points[i].y(), c.points[i].z());
    out->width = static_cast<std::uint32_t>(out->points.size());
    out->height = 1;
  }
  return out;
}

// Indices of the dense copy back to the cloud's points.
std::vector<std::uint32_t> ValidIndices(const PointCloud& c) {
  std::vector<std::uint32_t> v;
  for (std::uint32_t i = 0; i < c.size(); ++i)
    if (c.IsValid(i)) v.push_back(i);
  return v;
}

MethodRun Omps(const BenchFrame& f) {
  const auto cloud = ToPcl(f.cloud, true);
  MethodRun run;
  const auto t0 = Clock::now();
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
  ne.setMaxDepthChangeFactor(0.02f);
  ne.setNormalSmoothingSize(20.0f);
  ne.setInputCloud(cloud);
  ne.compute(*normals);
  pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
  mps.setMinInliers(1000);
  mps.setAngularThreshold(0.017453 * 3.0);
  mps.setDistanceThreshold(0.02);
  mps.setInputNormals(normals);
  mps.setInputCloud(cloud);
  std::vector<pcl::PlanarRegion<pcl::PointXYZ>, Eigen::aligned_allocator<pcl::PlanarRegion<pcl::PointXYZ>>> regions;
  std::vector<pcl::ModelCoefficients> coefficients;
  std::vector<pcl::PointIndices> inliers, label_indices, boundary_indices;
  pcl::PointCloud<pcl::Label>::Ptr labels(new pcl::PointCloud<pcl::Label>);
  mps.segmentAndRefine(regions, coefficients, inliers, labels, label_indices, boundary_indices);
  run.time_ms = Ms(t0, Clock::now());
  run.labels.assign(f.cloud.size(), 0);
  for (std::size_t k = 0; k < inliers.size(); ++k)
    for (int i : inliers[k].indices) run.labels[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(k + 1);
  return run;
}

MethodRun RegionGrowing(const BenchFrame& f) {
  const auto cloud = ToPcl(f.cloud, false);
  const auto back = ValidIndices(f.cloud);
  MethodRun run;
  const auto t0 = Clock::now();
  pcl::search::Search<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setSearchMethod(tree);
  ne.setInputCloud(cloud);
  ne.setKSearch(50);
  ne.compute(*normals);
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setMinClusterSize(100);
  rg.setMaxClusterSize(100000000);
  rg.setSearchMethod(tree);
  rg.setNumberOfNeighbours(30);
  rg.setInputCloud(cloud);
  rg.setInputNormals(normals);
  rg.setSmoothnessThreshold(static_cast<float>(3.0 / 180.0 * M_PI));
  rg.setCurvatureThreshold(1.0);
  std::vector<pcl::PointIndices> clusters;
  rg.extract(clusters);
  run.time_ms = Ms(t0, Clock::now());
  run.labels.assign(f.cloud.size(), 0);
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k].indices) run.labels[back[static_cast<std::size_t>(i)]] = static_cast<std::uint32_t>(k + 1);
  return run;
}

// Iterative RANSAC: the largest plane, removed, until a plane has under 1 % of the valid points
// (at most 20 planes).
MethodRun IterativeSac(const BenchFrame& f) {
  auto cloud = ToPcl(f.cloud, false);
  std::vector<std::uint32_t> back = ValidIndices(f.cloud);
  const std::size_t min_points = std::max<std::size_t>(100, back.size() / 100);
  MethodRun run;
  run.labels.assign(f.cloud.size(), 0);
  const auto t0 = Clock::now();
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setMaxIterations(1000);
  seg.setDistanceThreshold(0.02);
  for (std::uint32_t plane = 1; plane <= 20 && cloud->size() >= min_points; ++plane) {
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.setInputCloud(cloud);
    seg.segment(*inliers, coefficients);
    if (inliers->indices.size() < min_points) break;
    std::vector<std::uint8_t> taken(cloud->size(), 0);
    for (int i : inliers->indices) {
      taken[static_cast<std::size_t>(i)] = 1;
      run.labels[back[static_cast<std::size_t>(i)]] = plane;
    }
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    extract.setInputCloud(cloud);
    extract.setIndices(inliers);
    extract.setNegative(true);
    auto rest = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    extract.filter(*rest);
    std::vector<std::uint32_t> kept;
    kept.reserve(rest->size());
    for (std::size_t i = 0; i < taken.size(); ++i)
      if (!taken[i]) kept.push_back(back[i]);
    back = std::move(kept);
    cloud = rest;
  }
  run.time_ms = Ms(t0, Clock::now());
  return run;
}

}  // namespace

std::vector<Method> PclMethods() {
  return {{"pcl omps+normals", true, false, Omps},
          {"pcl region growing", false, true, RegionGrowing},
          {"pcl iterative sac", false, true, IterativeSac}};
}

}  // namespace facet::bench
