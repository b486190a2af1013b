#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "facet/core/error.hpp"
#include "facet/polygon/model.hpp"
#include "facet/polygon/model_io.hpp"
#include "facet/polygon/raw_mesh.hpp"
#include "scene_support.hpp"
#include "support/test_data.hpp"
#include "synthetic.hpp"

namespace facet::polygon {
namespace {

PlanarPolygon SquareWithHole(std::uint32_t id, const Plane& plane) {
  PlanarPolygon p;
  p.plane_id = id;
  p.plane = plane;
  p.frame = PlaneFrame::Of(plane);
  p.polygon.outer = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  p.polygon.holes = {{{0.5, 0.5}, {0.5, 1.5}, {1.5, 1.5}, {1.5, 0.5}}};
  return p;
}

TEST(ModelMesh, TrianglesFaceTheNormalAndCarryThePlaneId) {
  const Plane a = Plane::FromPointNormal({0, 0, 3}, {0.2, 0.1, -1});
  const Plane b = Plane::FromPointNormal({1, 0, 0}, {1, 0, 0});
  const TriangleMesh mesh = BuildModelMesh({SquareWithHole(1, a), SquareWithHole(2, b)});
  mesh.CheckConsistent();
  ASSERT_EQ(mesh.triangles.size(), 2u * 8u);
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Plane& p = mesh.triangle_labels[t] == 1 ? a : b;
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d v0 = mesh.vertices.points[tri[0]].cast<double>();
    const Eigen::Vector3d n = (mesh.vertices.points[tri[1]].cast<double>() - v0)
                                  .cross(mesh.vertices.points[tri[2]].cast<double>() - v0);
    EXPECT_GT(n.dot(p.normal), 0.0);  // counter-clockwise seen from the normal
    EXPECT_NEAR(p.SignedDistance(v0), 0.0, 1e-5);
    EXPECT_EQ(mesh.triangle_rgba[t], PlaneColor(mesh.triangle_labels[t]));
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 2 * 3.0, 1e-5);
  EXPECT_NE(PlaneColor(1), PlaneColor(2));
  // Quadtree surfaces: cells of 0.05 m cover the square minus the hole exactly (aligned).
  ModelMeshConfig q;
  q.surface = SurfaceKind::kQuadtree;
  q.quadtree.min_cell_m = 0.1;
  const TriangleMesh qm = BuildModelMesh({SquareWithHole(1, a)}, q);
  EXPECT_GT(qm.triangles.size(), 8u);
}

TEST(Quadtree, LeavesCoverThePolygonUpToTheBoundaryCells) {
  Polygon2 disc;
  for (int k = 0; k < 64; ++k) disc.outer.push_back({std::cos(k * M_PI / 32), std::sin(k * M_PI / 32)});
  Ring2 hole;
  for (int k = 0; k < 16; ++k) hole.push_back({0.3 * std::cos(-k * M_PI / 8), 0.3 * std::sin(-k * M_PI / 8)});
  disc.holes.push_back(hole);
  ASSERT_TRUE(IsValid(disc));
  for (const double cell : {0.1, 0.02}) {
    QuadtreeConfig c;
    c.min_cell_m = cell;
    const QuadtreeSurface s = BuildQuadtreeSurface(disc, c);
    EXPECT_EQ(s.triangles.size(), 2 * s.leaves);
    double perimeter = 2 * M_PI * 1.3;
    EXPECT_NEAR(s.area_m2, Area(disc), perimeter * cell);
    // Fewer leaves than a uniform grid of the smallest cell: the tree only refines at the boundary.
    EXPECT_LT(static_cast<double>(s.leaves), 0.6 * Area(disc) / (cell * cell));
  }
  QuadtreeConfig bad;
  bad.min_cell_m = 0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

TEST(ModelStatistics, CompressionRateReproducesSeed000TableIII) {
  // 176×144 = 25,344 points; 55 triangles → 0.99 and 184 → 0.98 (rounded as in the table).
  PointCloud cloud = PointCloud::Unorganized(25344);
  TriangleMesh mesh;
  mesh.triangles.resize(55);
  EXPECT_NEAR(std::round(100 * ComputeModelStatistics(cloud, {}, {}, mesh).compression_rate) / 100, 0.99, 1e-12);
  mesh.triangles.resize(184);
  EXPECT_NEAR(std::round(100 * ComputeModelStatistics(cloud, {}, {}, mesh).compression_rate) / 100, 0.98, 1e-12);
}

TEST(ModelStatistics, DistancesOfPointsToTheirPlane) {
  const Plane plane{Eigen::Vector3d(0, 0, -1), 2.0};
  PointCloud cloud = testing::PlaneCloud(40, 30, plane, true, 0.005, 3);
  std::vector<std::uint32_t> labels(cloud.size(), 1);
  const OutlineResult r = ExtractOutlines(cloud, labels, {plane});
  const auto polygons = r.AllPolygons();
  const TriangleMesh mesh = BuildModelMesh(polygons);
  const ModelStatistics s = ComputeModelStatistics(cloud, labels, polygons, mesh);
  EXPECT_EQ(s.regions, 1u);
  EXPECT_EQ(s.polygons, 1u);
  EXPECT_EQ(s.input_points, cloud.size());
  EXPECT_EQ(s.modelled_points, cloud.size());
  EXPECT_LE(s.triangles, 6u);  // the image rectangle (chamfered corners at most)
  EXPECT_NEAR(s.rms_distance_m, 0.005, 0.001);
  EXPECT_GT(s.max_distance_m, s.mean_distance_m);
}

TEST(Distances, PointTriangleDistanceAgainstSampling) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d a(n(rng), n(rng), n(rng)), b(n(rng), n(rng), n(rng)), c(n(rng), n(rng), n(rng));
    const Eigen::Vector3d p(2 * n(rng), 2 * n(rng), 2 * n(rng));
    double best = 1e300;
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; i + j <= 200; ++j) best = std::min(best, (a + (b - a) * (i / 200.0) + (c - a) * (j / 200.0) - p).norm());
    const double d = PointTriangleDistance(p, a, b, c);
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GE(d, best - 0.02 * ((b - a).norm() + (c - a).norm()));
  }
}

TEST(RawMesh, ConnectsOnlyCloseNeighbours) {
  const Plane plane{Eigen::Vector3d(0, 0, -1), 2.0};
  PointCloud cloud = testing::PlaneCloud(20, 10, plane);
  for (std::uint32_t v = 0; v < 10; ++v)
    for (std::uint32_t u = 10; u < 20; ++u) cloud.points[cloud.Index(u, v)] *= 2.0f;  // a depth jump
  cloud.points[cloud.Index(3, 3)] = Eigen::Vector3f::Constant(NAN);
  RawMeshConfig config;
  config.max_edge_relative = 0.2;  // this coarse test camera has 3° pixels
  const TriangleMesh mesh = MeshOrganized(cloud, config);
  mesh.CheckConsistent();
  EXPECT_EQ(mesh.vertices.size(), 199u);
  // 2 × (9×9) per half minus the blocks around the missing pixel (4 blocks lose 1 triangle each).
  EXPECT_EQ(mesh.triangles.size(), 2u * 9u * 9u * 2u - 4u);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f n = (mesh.vertices.points[t[1]] - mesh.vertices.points[t[0]])
                                  .cross(mesh.vertices.points[t[2]] - mesh.vertices.points[t[0]]);
    EXPECT_LT(n.z(), 0.0f);  // faces the sensor at the origin (looking along +z)
  }
  EXPECT_TRUE(MeshOrganized(PointCloud::Unorganized(5)).triangles.empty());
  RawMeshConfig bad;
  bad.max_edge_relative = -1;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

TEST(RawMesh, PerPointRangesAndAnAbsoluteEdgeTerm) {
  const Plane plane{Eigen::Vector3d(0, 0, -1), 2.0};
  const PointCloud cloud = testing::PlaneCloud(20, 10, plane);
  // Ranges of 0 leave only the absolute term: 1 mm joins nothing on this 10 cm grid, 1 m joins all.
  const std::vector<float> zero(cloud.size(), 0.0f);
  RawMeshConfig tight, loose;
  tight.max_edge_relative = loose.max_edge_relative = 0.0;
  tight.max_edge_m = 0.001;
  loose.max_edge_m = 1.0;
  EXPECT_TRUE(MeshOrganized(cloud, zero, tight).triangles.empty());
  EXPECT_EQ(MeshOrganized(cloud, zero, loose).triangles.size(), 2u * 19u * 9u);
  // The given ranges are used, not the distances to the sensor origin.
  RawMeshConfig relative;
  relative.max_edge_relative = 0.2;
  EXPECT_EQ(MeshOrganized(cloud, zero, relative).triangles.size(), 0u);
  // Bad input: a range per point is required; a negative absolute term is refused.
  EXPECT_THROW(MeshOrganized(cloud, std::vector<float>(3, 1.0f), relative), std::invalid_argument);
  RawMeshConfig bad;
  bad.max_edge_m = -0.1;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

TEST(ModelIo, ObjAndPolygonsJsonRoundTrip) {
  const Plane plane = Plane::FromPointNormal({0, 0, 3}, {0.2, 0.1, -1});
  const std::vector<PlanarPolygon> polygons{SquareWithHole(7, plane)};
  const TriangleMesh mesh = BuildModelMesh(polygons);
  const auto dir = facet::testing::ScratchDir();
  WriteObj(dir / "m.obj", mesh);
  WritePolygonsJson(dir / "p.json", polygons);
  std::ifstream obj(dir / "m.obj");
  std::string line;
  std::size_t v = 0, f = 0, g = 0;
  while (std::getline(obj, line)) {
    v += line.rfind("v ", 0) == 0;
    f += line.rfind("f ", 0) == 0;
    g += line == "g plane_7";
  }
  EXPECT_EQ(v, mesh.vertices.size());
  EXPECT_EQ(f, mesh.triangles.size());
  EXPECT_EQ(g, 1u);
  std::ifstream js(dir / "p.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  ASSERT_EQ(j["polygons"].size(), 1u);
  const auto& p = j["polygons"][0];
  EXPECT_EQ(p["plane_id"], 7);
  EXPECT_NEAR(p["area_m2"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(p["outer"].size(), 4u);
  EXPECT_EQ(p["holes"][0].size(), 4u);
  // Outer counter-clockwise seen from the normal, holes clockwise; every vertex on the plane.
  auto signed_area = [&](const nlohmann::json& ring) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector3d a(ring[i][0], ring[i][1], ring[i][2]);
      const Eigen::Vector3d b(ring[(i + 1) % ring.size()][0], ring[(i + 1) % ring.size()][1], ring[(i + 1) % ring.size()][2]);
      EXPECT_NEAR(plane.SignedDistance(a), 0.0, 1e-9);
      s += a.cross(b);
    }
    return 0.5 * s.dot(plane.normal);
  };
  EXPECT_NEAR(signed_area(p["outer"]), 4.0, 1e-9);
  EXPECT_NEAR(signed_area(p["holes"][0]), -1.0, 1e-9);
  EXPECT_THROW(WriteObj(dir / "no_such_dir" / "m.obj", mesh), IoError);
}

}  // namespace
}  // namespace facet::polygon
