// Real Kinect frames (pcl-mOSD-kinect-objects): the concave outline of the table leaves out the
// footprints of the objects standing on it. An object that stands on the table (its lowest point
// within 2 cm of the table plane; objects stacked on others are skipped) has its centroid, dropped
// onto the table plane, inside its footprint; the table's outline must not contain it (the
// object's place is a hole or a notch), while the table's convex hull does (so the check can fail).
#include <gtest/gtest.h>

#include <map>

#include "facet/io/pcd.hpp"
#include "facet/polygon/outline.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "support/test_data.hpp"

namespace facet::polygon {
namespace {

constexpr const char* kDir = "pcl-mOSD-kinect-objects/segmentation/mOSD/test/";

struct FrameCounts {
  std::size_t objects = 0;            ///< objects whose dropped centroid is inside the table's hull
  std::size_t inside_outline = 0;     ///< of those, inside the concave outline (a failure)
};

FrameCounts CheckFrame(const std::filesystem::path& path) {
  SCOPED_TRACE(path.string());
  const PointCloud cloud = io::ReadPcd(path);
  GrowConfig config;
  config.thresholds.noise_aware = true;
  config.thresholds.noise = RangeNoiseModel::Kinect();
  const SegmentationResult seg = GrowRegionsOrganized(cloud, config);
  std::map<std::uint32_t, std::size_t> on_table;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (cloud.labels[i] >= 1 && cloud.labels[i] <= 9 && seg.labels[i] != 0) ++on_table[seg.labels[i]];
  std::uint32_t table = 0;
  std::size_t best = 0;
  for (const auto& [id, n] : on_table)
    if (n > best) std::tie(table, best) = std::pair{id, n};
  EXPECT_NE(table, 0u);
  if (table == 0) return {};
  std::vector<Plane> planes;
  for (const SegmentedPlane& p : seg.planes) planes.push_back(p.plane);
  const OutlineResult concave = ExtractOutlines(cloud, seg.labels, planes);
  OutlineConfig hull_config;
  hull_config.method = OutlineMethod::kConvex;
  const OutlineResult hull = ExtractOutlines(cloud, seg.labels, planes, hull_config);
  for (const PlanarPolygon& p : concave.regions[table - 1].polygons) EXPECT_TRUE(IsValid(p.polygon));

  std::map<std::uint32_t, Eigen::Vector3d> sum;
  std::map<std::uint32_t, std::size_t> count;
  std::map<std::uint32_t, double> lowest;  ///< least distance of an object point to the table plane
  const Plane& table_plane = seg.planes[table - 1].plane;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.labels[i] < 10 || !cloud.IsValid(i)) continue;
    const std::uint32_t k = cloud.labels[i] / 10;
    if (!sum.count(k)) sum[k] = Eigen::Vector3d::Zero();
    sum[k] += cloud.points[i].cast<double>();
    ++count[k];
    const double h = std::abs(table_plane.SignedDistance(cloud.points[i].cast<double>()));
    lowest[k] = lowest.count(k) ? std::min(lowest[k], h) : h;
  }
  FrameCounts c;
  for (const auto& [k, s] : sum) {
    if (count[k] < 200) continue;     // a few stray labelled pixels, not an object
    if (lowest[k] > 0.02) continue;   // stacked on another object
    const Eigen::Vector3d centroid = s / static_cast<double>(count[k]);
    auto inside = [&](const OutlineResult& r) {
      for (const PlanarPolygon& p : r.regions[table - 1].polygons)
        if (PointInPolygon(p.polygon, p.frame.ToPlane(centroid))) return true;
      return false;
    };
    if (!inside(hull)) continue;  // e.g. an object beside the table
    ++c.objects;
    if (inside(concave)) {
      ++c.inside_outline;
      ADD_FAILURE() << "object " << k << ": its footprint is covered by the table outline";
    }
  }
  return c;
}

TEST(MosdTableOutline, LeavesOutTheFootprintsOfTheObjects) {
  FACET_REQUIRE_SHARED(dir, kDir);
  std::size_t frames = 0, objects = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pcd") continue;
    const FrameCounts c = CheckFrame(entry.path());
    objects += c.objects;
    ++frames;
  }
  EXPECT_GE(frames, 30u);
  EXPECT_GE(objects, 30u) << "objects standing inside the table's convex hull";
}

}  // namespace
}  // namespace facet::polygon
