// Degenerate clouds give an empty result with a status; bad parameters throw naming the field.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "facet/segmentation/grow_largest.hpp"
#include "facet/segmentation/ransac_icp.hpp"
#include "facet/segmentation/region_growing.hpp"

namespace facet {
namespace {

using Segmenter = std::function<SegmentationResult(const PointCloud&)>;

std::vector<std::pair<std::string, Segmenter>> AllMethods() {
  return {{"grow", [](const PointCloud& c) { return GrowRegionsOrganized(c, GrowConfig{}); }},
          {"grow-cells",
           [](const PointCloud& c) {
             GrowConfig g;
             g.grow_cells = true;
             return GrowRegionsOrganized(c, g);
           }},
          {"grow-unorganized", [](const PointCloud& c) { return GrowRegionsUnorganized(c, GrowConfig{}); }},
          {"grow-largest", [](const PointCloud& c) { return GrowLargestPlanes(c, GrowLargestConfig{}); }},
          {"ransac-icp", [](const PointCloud& c) { return ExtractPlanesRansacIcp(c, RansacIcpConfig{}); }},
          // The noise-aware mode runs the bounded, connected collection (connected_collection).
          {"ransac-icp-connected",
           [](const PointCloud& c) {
             RansacIcpConfig r;
             r.noise_aware = true;
             r.noise = RangeNoiseModel::Kinect();
             return ExtractPlanesRansacIcp(c, r);
           }},
          // The noise-aware modes with the local-offset test on (LocalOffsetConfig).
          {"grow-local-offsets",
           [](const PointCloud& c) {
             GrowConfig g;
             g.thresholds.noise_aware = true;
             g.thresholds.noise = RangeNoiseModel::Kinect();
             g.local_offsets.enabled = true;
             return GrowRegionsOrganized(c, g);
           }},
          {"ransac-icp-local-offsets", [](const PointCloud& c) {
             RansacIcpConfig r;
             r.noise_aware = true;
             r.noise = RangeNoiseModel::Kinect();
             r.local_offsets.enabled = true;
             return ExtractPlanesRansacIcp(c, r);
           }}};
}

void ExpectEmpty(const PointCloud& cloud, SegmentationStatus status) {
  for (const auto& [name, segment] : AllMethods()) {
    const SegmentationResult r = segment(cloud);
    EXPECT_EQ(r.status, status) << name << ": " << ToString(r.status);
    EXPECT_TRUE(r.planes.empty()) << name;
    EXPECT_EQ(r.labels.size(), cloud.size()) << name;
    for (std::uint32_t l : r.labels) ASSERT_EQ(l, 0u) << name;
    EXPECT_EQ(r.unexplained_count, cloud.CountValid()) << name;
  }
}

PointCloud Grid(std::uint32_t w, std::uint32_t h,
                const std::function<Eigen::Vector3f(std::uint32_t, std::uint32_t)>& f) {
  PointCloud c = PointCloud::Organized(w, h);
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) c.points[c.Index(u, v)] = f(u, v);
  return c;
}

TEST(SegmentationBadInput, EmptyCloud) { ExpectEmpty(PointCloud{}, SegmentationStatus::kEmptyCloud); }

TEST(SegmentationBadInput, AllNan) {
  ExpectEmpty(PointCloud::Organized(40, 30), SegmentationStatus::kNoValidPoints);
}

TEST(SegmentationBadInput, FewerPointsThanTheta) {
  ExpectEmpty(Grid(7, 7,
                   [](std::uint32_t u, std::uint32_t v) {
                     return Eigen::Vector3f(0.01f * static_cast<float>(u), 0.01f * static_cast<float>(v),
                                            1.0f);
                   }),
              SegmentationStatus::kTooFewPoints);
}

TEST(SegmentationBadInput, IdenticalPoints) {
  ExpectEmpty(Grid(40, 30, [](std::uint32_t, std::uint32_t) { return Eigen::Vector3f(0.5f, 0.2f, 2.0f); }),
              SegmentationStatus::kDegenerate);
}

TEST(SegmentationBadInput, CollinearPoints) {
  ExpectEmpty(Grid(40, 30,
                   [](std::uint32_t u, std::uint32_t v) {
                     return Eigen::Vector3f(0.001f * static_cast<float>(u + 40 * v), 0.0f, 2.0f);
                   }),
              SegmentationStatus::kDegenerate);
}

TEST(SegmentationBadInput, InconsistentCloudThrows) {
  PointCloud c = PointCloud::Organized(10, 10);
  c.width = 11;
  EXPECT_THROW(GrowRegionsOrganized(c, GrowConfig{}), std::invalid_argument);
}

void ExpectThrowsNaming(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(SegmentationValidate, NanAndNegativeParametersNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const PointCloud cloud = PointCloud::Organized(4, 4);
  for (double bad : {nan, -0.1, 0.0}) {
    GrowConfig g;
    g.thresholds.delta_m = bad;
    ExpectThrowsNaming([&] { GrowRegionsOrganized(cloud, g); }, "delta_m");
    g = GrowConfig{};
    g.thresholds.epsilon_m2 = bad;
    ExpectThrowsNaming([&] { Validate(g); }, "epsilon_m2");
    g = GrowConfig{};
    g.thresholds.gamma_m = bad;
    ExpectThrowsNaming([&] { Validate(g); }, "gamma_m");
    RansacIcpConfig r;
    r.epsilon_m = bad;
    ExpectThrowsNaming([&] { ExtractPlanesRansacIcp(cloud, r); }, "epsilon_m");
    r = RansacIcpConfig{};
    r.max_normalized_mse = bad;
    ExpectThrowsNaming([&] { ExtractPlanesRansacIcp(cloud, r); }, "max_normalized_mse");
    GrowLargestConfig l;
    l.thresholds.gamma_sigmas = bad;
    ExpectThrowsNaming([&] { GrowLargestPlanes(cloud, l); }, "gamma_sigmas");
  }
  GrowConfig g;
  g.thresholds.theta = 1;
  ExpectThrowsNaming([&] { Validate(g); }, "theta");
  g = GrowConfig{};
  g.cell_size_px = 9;
  ExpectThrowsNaming([&] { Validate(g); }, "cell_size_px");
  g = GrowConfig{};
  g.grow_cell_size_px = 17;
  ExpectThrowsNaming([&] { Validate(g); }, "grow_cell_size_px");
  g = GrowConfig{};
  g.thresholds.noise_aware = true;
  g.thresholds.noise.b = -1.0;
  ExpectThrowsNaming([&] { Validate(g); }, "RangeNoiseModel.b");
  GrowLargestConfig l;
  l.seeds_per_round = 0;
  ExpectThrowsNaming([&] { Validate(l); }, "seeds_per_round");
  RansacIcpConfig r;
  r.min_points = 2;
  ExpectThrowsNaming([&] { Validate(r); }, "min_points");
  r = RansacIcpConfig{};
  r.local_fit_radius = 17;
  ExpectThrowsNaming([&] { Validate(r); }, "local_fit_radius");
}

}  // namespace
}  // namespace facet
