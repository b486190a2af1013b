// Merging the polygons of a simulated sequence's frames into one model (map_merge.hpp).
#include <gtest/gtest.h>

#include <map>

#include "facet/polygon/map_merge.hpp"
#include "scene_support.hpp"

namespace facet::polygon {
namespace {

struct Sequence {
  sensor::Scene scene;
  std::vector<testing::GroundTruthFrame> frames;
};

Sequence SimulateRoom(std::size_t frames, bool noisy) {
  const sensor::RoomConfig config;
  Sequence s{sensor::MakeRoom(config), {}};
  sensor::RangeCameraConfig camera = sensor::Sr3000Camera();
  if (!noisy) camera.noise = sensor::Noiseless();
  const std::vector<Pose3> path = sensor::RoomPath(config, frames);
  for (std::size_t i = 0; i < path.size(); ++i) s.frames.push_back(testing::Simulate(s.scene, path[i], camera, i + 1));
  return s;
}

// The union over the frames of the footprints on plane `poly` of the pixels that carry its id
// (the set of plane points that project into such a pixel), sampled on a 1 cm grid around the
// true polygon: its area and its connected parts of at least 10 cm².
struct Seen {
  double area_m2 = 0.0;
  std::size_t parts = 0;
};
Seen SeenFootprints(const sensor::Polygon& poly, const std::vector<testing::GroundTruthFrame>& frames) {
  constexpr double kStep = 0.01, kMargin = 0.2;
  Eigen::Vector2d lo = poly.outer[0], hi = lo;
  for (const Eigen::Vector2d& q : poly.outer) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  lo -= Eigen::Vector2d::Constant(kMargin);
  hi += Eigen::Vector2d::Constant(kMargin);
  const auto w = static_cast<std::size_t>((hi.x() - lo.x()) / kStep), h = static_cast<std::size_t>((hi.y() - lo.y()) / kStep);
  std::vector<std::uint32_t> seen(w * h, 0);
  for (std::size_t j = 0; j < h; ++j)
    for (std::size_t i = 0; i < w; ++i) {
      const Eigen::Vector3d world = poly.ToWorld(lo + kStep * Eigen::Vector2d(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5));
      for (const testing::GroundTruthFrame& f : frames) {
        const auto px = f.cloud.intrinsics->Project(f.T_world_sensor.Inverse() * world);
        if (!px) continue;
        const long u = std::lround(px->x()), v = std::lround(px->y());
        if (u < 0 || v < 0 || u >= static_cast<long>(f.cloud.width) || v >= static_cast<long>(f.cloud.height)) continue;
        if (f.labels[f.cloud.Index(static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(v))] == poly.labels.plane_id) {
          seen[j * w + i] = 1;
          break;
        }
      }
    }
  Seen out;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < seen.size(); ++start) {
    if (seen[start] != 1) continue;
    std::size_t cells = 0;
    stack = {start};
    seen[start] = 2;
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      ++cells;
      const std::size_t i = c % w, j = c / w;
      for (const std::size_t n : {i > 0 ? c - 1 : c, i + 1 < w ? c + 1 : c, j > 0 ? c - w : c, j + 1 < h ? c + w : c})
        if (seen[n] == 1) {
          seen[n] = 2;
          stack.push_back(n);
        }
    }
    out.area_m2 += static_cast<double>(cells) * kStep * kStep;
    if (static_cast<double>(cells) * kStep * kStep >= 1e-3) ++out.parts;
  }
  return out;
}

std::vector<FramePolygons> FrameOutlines(const Sequence& s) {
  std::vector<FramePolygons> frames;
  for (const testing::GroundTruthFrame& f : s.frames)
    frames.push_back({f.T_world_sensor, ExtractOutlines(f.cloud, f.labels, f.planes).AllPolygons()});
  return frames;
}

// The scene polygon whose plane the merged polygon lies on (none: 0).
std::uint32_t TruePlane(const PlanarPolygon& p, const sensor::Scene& scene) {
  const Eigen::Vector3d c = p.frame.ToWorld(p.polygon.outer[0]);
  for (const sensor::Polygon& s : scene.polygons) {
    const Eigen::Vector3d n = s.Normal().normalized();
    if (std::abs(n.dot(p.plane.normal)) > std::cos(0.05) && std::abs(n.dot(c - s.origin)) < 0.05)
      return s.labels.plane_id;
  }
  return 0;
}

// Six frames of the simulated room, outlined one by one from their ground-truth labels and merged
// with the true poses: every large plane, seen in every frame, becomes one polygon per connected
// part of what the frames saw of it (the floor is cut by the box and the table), with the area of
// that union of pixel footprints within 2 %.
TEST(MapMerge, OnePolygonPerTruePlaneWithTheSeenArea) {
  for (const bool noisy : {false, true}) {
    SCOPED_TRACE(noisy ? "noisy" : "noiseless");
    const Sequence s = SimulateRoom(6, noisy);
    const std::vector<FramePolygons> frames = FrameOutlines(s);
    const MapMergeResult merged = MergeMapPolygons(frames);
    ASSERT_EQ(merged.status, MapMergeStatus::kOk);
    std::map<std::uint32_t, std::size_t> count;
    std::map<std::uint32_t, double> area;
    for (const PlanarPolygon& p : merged.polygons) {
      EXPECT_TRUE(IsValid(p.polygon)) << ToString(FindDefect(p.polygon));
      const std::uint32_t id = TruePlane(p, s.scene);
      ++count[id];
      area[id] += Area(p.polygon);
    }
    std::size_t input_per_plane = 0, checked = 0;
    for (const sensor::Polygon& poly : s.scene.polygons) {
      const std::uint32_t id = poly.labels.plane_id;
      const Seen truth = SeenFootprints(poly, s.frames);
      if (truth.area_m2 < 0.5) continue;  // small faces: the box and the table
      ++checked;
      std::size_t inputs = 0;
      for (const FramePolygons& f : frames)
        for (const PlanarPolygon& p : f.polygons) inputs += p.plane_id == id ? 1 : 0;
      input_per_plane = std::max(input_per_plane, inputs);
      EXPECT_EQ(count[id], truth.parts) << "plane " << id;
      EXPECT_NEAR(area[id], truth.area_m2, 0.02 * truth.area_m2) << "plane " << id;
    }
    EXPECT_GE(checked, 5u);
    EXPECT_GE(input_per_plane, 6u);  // every large plane is seen in every frame: merging happened
    EXPECT_LT(merged.polygons.size(), merged.input_polygons);
  }
}

TEST(MapMerge, KeepsPlanesApartThatAreParallelButOffsetOrTurned) {
  auto square = [](double x0) {
    PlanarPolygon p;
    p.plane = Plane{Eigen::Vector3d::UnitZ(), 0.0};
    p.frame = PlaneFrame::Of(p.plane);
    p.polygon.outer = {{x0, 0.0}, {x0 + 1.0, 0.0}, {x0 + 1.0, 1.0}, {x0, 1.0}};
    return p;
  };
  // Two overlapping unit squares on z = 0 merge into one 1.5 m² polygon.
  FramePolygons a{Pose3(), {square(0.0)}};
  FramePolygons b{Pose3(), {square(0.5)}};
  MapMergeResult r = MergeMapPolygons({a, b});
  ASSERT_EQ(r.polygons.size(), 1u);
  EXPECT_NEAR(Area(r.polygons[0].polygon), 1.5, 0.02);
  EXPECT_EQ(r.merged_groups, 1u);
  // The second frame lifted by 10 cm (beyond max_offset_m) or tilted by 10°: nothing merges.
  FramePolygons lifted{Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0.1)), {square(0.5)}};
  EXPECT_EQ(MergeMapPolygons({a, lifted}).polygons.size(), 2u);
  FramePolygons tilted{Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(0.1745, Eigen::Vector3d::UnitY())),
                             Eigen::Vector3d::Zero()),
                       {square(0.5)}};
  EXPECT_EQ(MergeMapPolygons({a, tilted}).polygons.size(), 2u);
  // Apart by 5 cm on one plane: two polygons; touching: one.
  EXPECT_EQ(MergeMapPolygons({a, FramePolygons{Pose3(), {square(1.05)}}}).polygons.size(), 2u);
  r = MergeMapPolygons({a, FramePolygons{Pose3(), {square(1.0)}}});
  ASSERT_EQ(r.polygons.size(), 1u);
  EXPECT_NEAR(Area(r.polygons[0].polygon), 2.0, 0.03);
}

TEST(MapMerge, BadInputGivesAStatusOrANamedError) {
  EXPECT_EQ(MergeMapPolygons({}).status, MapMergeStatus::kNoPolygons);
  PlanarPolygon bad;
  bad.plane = Plane{Eigen::Vector3d::UnitZ(), 0.0};
  bad.frame = PlaneFrame::Of(bad.plane);
  bad.polygon.outer = {{0, 0}, {1, 0}, {std::nan(""), 1}};
  EXPECT_EQ(MergeMapPolygons({FramePolygons{Pose3(), {bad}}}).status, MapMergeStatus::kNoPolygons);
  bad.polygon.outer = {{0, 0}, {1e6, 0}, {0, 1e6}};  // a huge polygon: the raster cell grows
  const MapMergeResult huge = MergeMapPolygons({FramePolygons{Pose3(), {bad}}});
  ASSERT_EQ(huge.status, MapMergeStatus::kOk);
  EXPECT_GT(huge.cell_m, 100.0);
  ASSERT_EQ(huge.polygons.size(), 1u);
  EXPECT_TRUE(IsValid(huge.polygons[0].polygon));
  EXPECT_NEAR(Area(huge.polygons[0].polygon), 5e11, 0.01 * 5e11);
  bad.polygon.outer = {{0, 0}, {1e300, 0}, {0, 1e300}};  // infinite area: skipped
  EXPECT_EQ(MergeMapPolygons({FramePolygons{Pose3(), {bad}}}).status, MapMergeStatus::kNoPolygons);
  MapMergeConfig config;
  config.cell_m = 0.0;
  EXPECT_THROW(MergeMapPolygons({}, config), std::invalid_argument);
  config = {};
  config.max_angle_deg = 90.0;
  EXPECT_THROW(MergeMapPolygons({}, config), std::invalid_argument);
}

}  // namespace
}  // namespace facet::polygon
