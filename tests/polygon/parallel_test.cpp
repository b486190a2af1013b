// Parallel outlines (OutlineConfig::threads, ModelMeshConfig::threads) against the serial run,
// bit for bit, on random and simulated label images; the trace's row bands against one band.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "../../src/polygon/detail/label_contours.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/outline.hpp"
#include "scene_support.hpp"
#include "synthetic.hpp"

namespace facet::polygon {
namespace {

// Every field of two outline results, doubles compared with == (the same bits, not merely close).
void ExpectSameOutlines(const OutlineResult& a, const OutlineResult& b, const std::string& what) {
  ASSERT_EQ(a.regions.size(), b.regions.size()) << what;
  for (std::size_t k = 0; k < a.regions.size(); ++k) {
    const RegionOutline &x = a.regions[k], &y = b.regions[k];
    EXPECT_EQ(x.plane_id, y.plane_id) << what;
    EXPECT_EQ(x.status, y.status) << what << " region " << k;
    EXPECT_EQ(x.point_count, y.point_count) << what;
    EXPECT_EQ(x.rms_plane_distance_m, y.rms_plane_distance_m) << what;
    EXPECT_EQ(x.tolerance, y.tolerance) << what << " region " << k;
    EXPECT_EQ(x.used_grid_fallback, y.used_grid_fallback) << what;
    ASSERT_EQ(x.polygons.size(), y.polygons.size()) << what << " region " << k;
    for (std::size_t p = 0; p < x.polygons.size(); ++p) {
      EXPECT_EQ(x.polygons[p].plane_id, y.polygons[p].plane_id) << what;
      EXPECT_EQ(x.polygons[p].polygon.outer, y.polygons[p].polygon.outer)
          << what << " region " << k << " part " << p;
      EXPECT_EQ(x.polygons[p].polygon.holes, y.polygons[p].polygon.holes)
          << what << " region " << k << " part " << p;
    }
  }
}

void ExpectSameMeshes(const TriangleMesh& a, const TriangleMesh& b, const std::string& what) {
  EXPECT_EQ(a.vertices.points, b.vertices.points) << what;
  EXPECT_EQ(a.triangles, b.triangles) << what;
  EXPECT_EQ(a.triangle_labels, b.triangle_labels) << what;
  EXPECT_EQ(a.triangle_rgba, b.triangle_rgba) << what;
}

// The outlines and the mesh with 1 (serial), 2, 4 and 0 (TBB's default) threads: all the same.
// Returns the polygons found (so the callers can check that the inputs are not trivial).
std::size_t ExpectSameForEveryThreadCount(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                                          const std::vector<Plane>& planes, OutlineConfig config,
                                          const std::string& what) {
  EXPECT_EQ(OutlineConfig{}.threads, 1);  // the default is serial
  config.threads = 1;
  const OutlineResult serial = ExtractOutlines(cloud, labels, planes, config);
  const TriangleMesh serial_mesh = BuildModelMesh(serial.AllPolygons(), {SurfaceKind::kPolygons, {}, 1});
  for (const int threads : {2, 4, 0}) {
    config.threads = threads;
    const std::string label = what + " threads " + std::to_string(threads);
    const OutlineResult parallel = ExtractOutlines(cloud, labels, planes, config);
    ExpectSameOutlines(serial, parallel, label);
    ExpectSameMeshes(serial_mesh,
                     BuildModelMesh(parallel.AllPolygons(), {SurfaceKind::kPolygons, {}, threads}), label);
  }
  return serial.AllPolygons().size();
}

// Random label images (blobs with holes and salt, up to 7 labels, three kinds of rays, noise):
// the parallel outlines are the serial ones bit for bit.
TEST(ParallelOutlines, RandomLabelImagesEqualTheSerialOnes) {
  std::mt19937_64 rng(16);
  const Plane plane = Plane::FromPointNormal({0, 0, 2.5}, Eigen::Vector3d(0.3, -0.2, -1.0));
  std::size_t polygons = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const std::uint32_t w = trial % 3 == 0 ? 160 : 90, h = trial % 3 == 0 ? 150 : 70;  // 150 rows: 2 bands
    const std::uint32_t labels_n = 2 + static_cast<std::uint32_t>(trial % 6);
    const PointCloud cloud = testing::PlaneCloud(w, h, plane, trial % 2 == 0, trial % 4 < 2 ? 0.0 : 0.01,
                                                 trial, trial % 4 == 3 ? 0.004 : 0.0);
    const auto labels = testing::RandomBlobs(w, h, labels_n, rng);
    OutlineConfig config;
    if (trial % 2 == 1) {  // every part and hole, down to single pixels
      config.min_polygon_area_m2 = 0.0;
      config.min_hole_area_m2 = 0.0;
    }
    polygons += ExpectSameForEveryThreadCount(cloud, labels, std::vector<Plane>(labels_n, plane), config,
                                              "trial " + std::to_string(trial));
    if (HasFailure()) return;
  }
  EXPECT_GT(polygons, 1000u);
}

// Simulated frames with their ground-truth labels (the room at the Kinect's 640×480, noisy; the
// three walls at the SR-3000's), the concave outlines and, on the room, the convex ones and an
// unorganized copy (the grid method per region).
TEST(ParallelOutlines, SimulatedFramesEqualTheSerialOnes) {
  const sensor::RoomConfig room;
  const testing::GroundTruthFrame kinect =
      testing::Simulate(sensor::MakeRoom(room), sensor::RoomPath(room, 1)[0], sensor::KinectCamera());
  EXPECT_GT(ExpectSameForEveryThreadCount(kinect.cloud, kinect.labels, kinect.planes, {}, "kinect room"),
            10u);
  OutlineConfig convex;
  convex.method = OutlineMethod::kConvex;
  EXPECT_GT(ExpectSameForEveryThreadCount(kinect.cloud, kinect.labels, kinect.planes, convex, "convex"), 5u);
  PointCloud unorganized = kinect.cloud;
  unorganized.width = static_cast<std::uint32_t>(unorganized.points.size());
  unorganized.height = 1;
  unorganized.intrinsics.reset();
  EXPECT_GT(ExpectSameForEveryThreadCount(unorganized, kinect.labels, kinect.planes, {}, "unorganized"), 5u);
  sensor::ThreeWallsConfig walls;
  const sensor::Scene scene = sensor::MakeThreeWalls(walls);
  const testing::GroundTruthFrame sr =
      testing::Simulate(scene, sensor::ThreeWallsPath(walls, 1)[0], sensor::Sr3000Camera());
  EXPECT_GT(ExpectSameForEveryThreadCount(sr.cloud, sr.labels, sr.planes, {}, "three walls"), 2u);
}

// Called from inside a caller's arena of one thread and from a caller's own parallel loop (nested
// parallelism): the same outlines.
TEST(ParallelOutlines, InsideACallersArenaAndNestedLoops) {
  std::mt19937_64 rng(3);
  const Plane plane = Plane::FromPointNormal({0, 0, 2.5}, Eigen::Vector3d(0.1, -0.2, -1.0));
  const PointCloud cloud = testing::PlaneCloud(200, 160, plane);
  const auto labels = testing::RandomBlobs(200, 160, 5, rng);
  const std::vector<Plane> planes(5, plane);
  OutlineConfig serial_config;
  serial_config.threads = 1;
  const OutlineResult serial = ExtractOutlines(cloud, labels, planes, serial_config);
  ASSERT_FALSE(serial.AllPolygons().empty());
  OutlineConfig tbb_default;
  tbb_default.threads = 0;
  oneapi::tbb::task_arena one(1);
  one.execute(
      [&] { ExpectSameOutlines(serial, ExtractOutlines(cloud, labels, planes, tbb_default), "arena of 1"); });
  std::vector<OutlineResult> results(8);
  oneapi::tbb::parallel_for(std::size_t{0}, results.size(), [&](std::size_t i) {
    results[i] = ExtractOutlines(cloud, labels, planes, tbb_default);
  });
  for (const OutlineResult& r : results) ExpectSameOutlines(serial, r, "nested");
}

// The trace's row bands: every band count gives the serial rings (labels, vertices, areas, order)
// and the same dropped counts and boxes.
TEST(ParallelOutlines, TraceBandsEqualOneBand) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    const std::uint32_t w = 50 + 7 * static_cast<std::uint32_t>(trial % 5),
                        h = 40 + 11 * static_cast<std::uint32_t>(trial % 4);
    const auto labels = testing::RandomBlobs(w, h, 4, rng);
    detail::SinglePixelDrop drop;
    drop.labels.resize(5);
    for (detail::SinglePixelDrop::Label& l : drop.labels) {  // w(x) = 1: drop every single-pixel ring
      l.az = 1.0;
      l.island_w = trial % 2 == 0 ? 0.5 : 2.0;
      l.hole_w = 0.5;
      if (trial % 4 < 2) l.outer_k = l.hole_k = 0.05;  // and walked rings under 20 px²
    }
    const detail::CornerRings one =
        detail::TraceCornerRings(labels, w, h, trial % 3 == 0 ? nullptr : &drop, 1);
    ASSERT_FALSE(one.rings.empty());
    for (const std::size_t bands : {2, 3, 5, 17, 1000}) {
      const detail::CornerRings many =
          detail::TraceCornerRings(labels, w, h, trial % 3 == 0 ? nullptr : &drop, bands);
      ASSERT_EQ(one.rings.size(), many.rings.size()) << "trial " << trial << " bands " << bands;
      for (std::size_t r = 0; r < one.rings.size(); ++r) {
        EXPECT_EQ(one.rings[r].label, many.rings[r].label);
        EXPECT_EQ(one.rings[r].first, many.rings[r].first);
        EXPECT_EQ(one.rings[r].count, many.rings[r].count);
        EXPECT_EQ(one.rings[r].signed_area_px, many.rings[r].signed_area_px);
      }
      ASSERT_EQ(one.vertices.size(), many.vertices.size());
      for (std::size_t v = 0; v < one.vertices.size(); ++v) {
        EXPECT_EQ(one.vertices[v].x, many.vertices[v].x);
        EXPECT_EQ(one.vertices[v].y, many.vertices[v].y);
        EXPECT_EQ(one.vertices[v].pixel, many.vertices[v].pixel);
      }
      EXPECT_EQ(one.dropped, many.dropped);
      EXPECT_EQ(one.dropped_island_box, many.dropped_island_box);
      if (HasFailure()) return;
    }
  }
}

TEST(ParallelOutlines, NegativeThreadCountsAreNamedErrors) {
  const Plane plane = Plane::FromPointNormal({0, 0, 2.0}, Eigen::Vector3d(0, 0, -1));
  const PointCloud cloud = testing::PlaneCloud(20, 10, plane);
  const std::vector<std::uint32_t> labels(cloud.size(), 1);
  OutlineConfig config;
  config.threads = -1;
  try {
    ExtractOutlines(cloud, labels, {plane}, config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
  ModelMeshConfig mesh;
  mesh.threads = -2;
  EXPECT_THROW(BuildModelMesh({}, mesh), std::invalid_argument);
}

}  // namespace
}  // namespace facet::polygon
