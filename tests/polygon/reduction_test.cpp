#include <gtest/gtest.h>

#include <stdexcept>

#include "facet/polygon/reduction.hpp"

namespace facet::polygon {
namespace {

// A 3×3 grid of vertices, two triangles per square: 8 triangles.
TriangleMesh GridMesh() {
  TriangleMesh mesh;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) mesh.vertices.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  for (std::uint32_t y = 0; y < 2; ++y)
    for (std::uint32_t x = 0; x < 2; ++x) {
      const std::uint32_t a = y * 3 + x, b = a + 1, c = a + 3, d = a + 4;
      mesh.triangles.push_back({a, b, d});
      mesh.triangles.push_back({a, d, c});
    }
  return mesh;
}

PlanarPolygon PolygonOf(std::uint32_t plane_id) {
  PlanarPolygon p;
  p.plane_id = plane_id;
  return p;
}

TEST(MeshReduction, SeedOnesCorridorNumbersGiveItsEightyFourPercent) {
  // Seed 001 §4: 163,336 raw triangles, 868 polygons, 24,996 triangles not approximated.
  MeshReduction part;
  part.raw_triangles = 163336;
  part.unapproximated_triangles = 24996;
  const MeshReduction r = CombineMeshReductions({part}, 868);
  ASSERT_TRUE(r.reduction.has_value());
  EXPECT_NEAR(*r.reduction, 0.842, 0.0005);
}

TEST(MeshReduction, OnlyTrianglesInsideOneModelledPlaneAreApproximated) {
  const TriangleMesh mesh = GridMesh();
  // Left and middle columns plane 1, right column plane 2 (no polygon), centre unlabelled.
  std::vector<std::uint32_t> labels = {1, 1, 2, 1, 0, 2, 1, 1, 2};
  MeshReduction r = ComputeMeshReduction(mesh, labels, {PolygonOf(1)});
  EXPECT_EQ(r.raw_triangles, 8u);
  EXPECT_EQ(r.polygons, 1u);
  // Every triangle touches the centre (0) or the right column (2) but (3, 7, 6).
  EXPECT_EQ(r.unapproximated_triangles, 7u);
  ASSERT_TRUE(r.reduction.has_value());
  EXPECT_DOUBLE_EQ(*r.reduction, 0.0);  // 1 polygon + 7 triangles for 8 raw triangles

  labels = {1, 1, 2, 1, 1, 2, 1, 1, 2};
  r = ComputeMeshReduction(mesh, labels, {PolygonOf(1)});
  EXPECT_EQ(r.unapproximated_triangles, 4u);  // the right squares mix planes 1 and 2
  r = ComputeMeshReduction(mesh, labels, {PolygonOf(1), PolygonOf(2)});
  EXPECT_EQ(r.unapproximated_triangles, 4u);  // still mixed: no triangle lies in plane 2 alone
  labels = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  r = ComputeMeshReduction(mesh, labels, {PolygonOf(1), PolygonOf(1)});
  EXPECT_EQ(r.unapproximated_triangles, 0u);
  EXPECT_DOUBLE_EQ(*r.reduction, 1.0 - 2.0 / 8.0);
  r = ComputeMeshReduction(mesh, labels, {});  // plane 1 has no polygon: nothing approximated
  EXPECT_EQ(r.unapproximated_triangles, 8u);
}

TEST(MeshReduction, NoRawTrianglesNoReductionAndMismatchedLabelsThrow) {
  TriangleMesh empty;
  empty.vertices.points.emplace_back(0.0f, 0.0f, 0.0f);
  const MeshReduction r = ComputeMeshReduction(empty, {1}, {PolygonOf(1)});
  EXPECT_EQ(r.raw_triangles, 0u);
  EXPECT_FALSE(r.reduction.has_value());
  EXPECT_FALSE(CombineMeshReductions({}, 3).reduction.has_value());
  EXPECT_THROW(ComputeMeshReduction(GridMesh(), {1, 1}, {}), std::invalid_argument);
  TriangleMesh bad = GridMesh();
  bad.triangles.push_back({0, 1, 99});
  EXPECT_THROW(ComputeMeshReduction(bad, std::vector<std::uint32_t>(9, 1), {}), std::invalid_argument);
}

}  // namespace
}  // namespace facet::polygon
