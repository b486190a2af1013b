// Seed 003's RANSAC + ICP with the bounded, connected collection (RansacIcpConfig::
// connected_collection): a curved surface comes out as planar patches, each one plane under the
// noise model; real Kinect frames with ground truth (pcl-mOSD-kinect-objects) keep their table.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "facet/io/pcd.hpp"
#include "facet/segmentation/ransac_icp.hpp"
#include "mosd_table.hpp"
#include "support/test_data.hpp"

namespace facet {
namespace {

RansacIcpConfig KinectRansac(bool connected) {
  RansacIcpConfig config;
  config.noise_aware = true;
  config.noise = RangeNoiseModel::Kinect();
  config.connected_collection = connected;
  return config;
}

// The near half of a vertical cylinder (axis along y, radius 1 m, 2.5 m ahead) seen by a
// 160 × 120 pinhole camera (f = 140 px) at the origin, range noise σ(r) of the Kinect model.
PointCloud Cylinder(std::uint64_t seed) {
  constexpr std::uint32_t kW = 160, kH = 120;
  constexpr double kF = 140.0, kRadius = 1.0, kAxisZ = 2.5;
  const RangeNoiseModel noise = RangeNoiseModel::Kinect();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  PointCloud cloud = PointCloud::Organized(kW, kH);
  for (std::uint32_t v = 0; v < kH; ++v)
    for (std::uint32_t u = 0; u < kW; ++u) {
      const Eigen::Vector3d ray((u - 0.5 * kW) / kF, (v - 0.5 * kH) / kF, 1.0);
      const double a = ray.x() * ray.x() + 1.0;  // x² + (z − z_c)² = R² along t·ray
      const double disc = kAxisZ * kAxisZ - a * (kAxisZ * kAxisZ - kRadius * kRadius);
      if (disc <= 0.0) continue;
      const double t = (kAxisZ - std::sqrt(disc)) / a;
      const double range = t * ray.norm();
      const double noisy = range + noise.Sigma(range) * gauss(rng);
      cloud.points[v * kW + u] = (ray.normalized() * noisy).cast<float>();
    }
  return cloud;
}

TEST(RansacIcpConnected, CurvedSurfaceComesOutAsPlanarPatches) {
  const PointCloud cloud = Cylinder(3);
  const RansacIcpConfig config = KinectRansac(true);
  const SegmentationResult r = ExtractPlanesRansacIcp(cloud, config);
  ASSERT_EQ(r.status, SegmentationStatus::kOk) << ToString(r.status);
  std::size_t valid = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) valid += cloud.IsValid(i) ? 1 : 0;
  // An unbounded plane through the cylinder fills its ±3σ slab and fails the one-surface check;
  // the bounded collection keeps the patches that are one plane within the noise.
  EXPECT_GE(r.planes.size(), 3u);
  EXPECT_LT(static_cast<double>(r.unexplained_count), 0.2 * static_cast<double>(valid));
  // Each patch is one plane under the noise model (what the collection's growth tests).
  std::map<std::uint32_t, std::pair<double, std::size_t>> z2;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (r.labels[i] == 0) continue;
    const Plane& plane = r.planes[r.labels[i] - 1].plane;
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    const double z = plane.SignedDistance(p) / config.noise.Sigma(p.norm());
    z2[r.labels[i]].first += z * z;
    ++z2[r.labels[i]].second;
  }
  for (const auto& [id, s] : z2) EXPECT_LE(s.first / static_cast<double>(s.second), 1.6) << "plane " << id;
}

TEST(RansacIcpConnected, DeterministicForAGivenSeed) {
  const PointCloud cloud = Cylinder(4);
  RansacIcpConfig config = KinectRansac(true);
  config.seed = 7;
  EXPECT_EQ(ExtractPlanesRansacIcp(cloud, config).labels, ExtractPlanesRansacIcp(cloud, config).labels);
}

// Bad pixels in the collection's path: every 7th pixel NaN, a block of pixels duplicating one
// point, the cylinder also as an unorganized cloud (the kd-tree neighbours). Each gives a status of
// kOk, at least one plane, labels within the planes, and no invalid point labelled.
TEST(RansacIcpConnected, NanHolesDuplicatesAndUnorganizedInput) {
  PointCloud organized = Cylinder(5);
  for (std::size_t i = 0; i < organized.size(); i += 7)
    organized.points[i] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (std::uint32_t v = 50; v < 60; ++v)
    for (std::uint32_t u = 70; u < 80; ++u)
      organized.points[organized.Index(u, v)] = organized.points[organized.Index(75, 55) + 1];
  PointCloud unorganized = organized;
  unorganized.width = static_cast<std::uint32_t>(unorganized.size());
  unorganized.height = 1;
  for (const PointCloud* cloud : {&organized, &unorganized}) {
    SCOPED_TRACE(cloud->organized() ? "organized" : "unorganized");
    const SegmentationResult r = ExtractPlanesRansacIcp(*cloud, KinectRansac(true));
    ASSERT_EQ(r.status, SegmentationStatus::kOk) << ToString(r.status);
    ASSERT_EQ(r.labels.size(), cloud->size());
    EXPECT_FALSE(r.planes.empty());
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      ASSERT_LE(r.labels[i], r.planes.size());
      if (!cloud->IsValid(i)) {
        EXPECT_EQ(r.labels[i], 0u) << "an invalid point labelled";
      }
    }
  }
}

// The mOSD check the grower's tests make (mosd_table.hpp), on RANSAC + ICP's planes.
void CheckMosdFrame(const std::filesystem::path& path) {
  SCOPED_TRACE(path.string());
  const PointCloud cloud = io::ReadPcd(path);
  ASSERT_EQ(cloud.labels.size(), cloud.size());
  test::ExpectTableFoundAndObjectsKeptApart(cloud, ExtractPlanesRansacIcp(cloud, KinectRansac(true)));
}

TEST(RansacIcpConnected, MosdAllFramesTableFoundAndObjectsKeptApart) {
  FACET_REQUIRE_SHARED(dir, "pcl-mOSD-kinect-objects/segmentation/mOSD/test/");
  std::size_t frames = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pcd") continue;
    CheckMosdFrame(entry.path());
    ++frames;
  }
  EXPECT_GE(frames, 30u);
}

}  // namespace
}  // namespace facet
