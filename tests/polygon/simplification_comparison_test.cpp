// Seed 001 §4 / fig. 8: our planar model against generic quadric mesh simplification (QSlim's
// algorithm, here meshoptimizer's meshopt_simplify) of the raw mesh, decimated to the same number
// of triangles; point-to-surface error on the same points.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/polygon/model.hpp"
#include "facet/polygon/raw_mesh.hpp"
#include "scene_support.hpp"

#ifdef FACET_HAVE_MESHOPTIMIZER
#include <meshoptimizer.h>
#endif

namespace facet::polygon {
namespace {

double Rms(const std::vector<double>& d) {
  double s = 0.0;
  for (const double x : d) s += x * x;
  return std::sqrt(s / static_cast<double>(d.size()));
}

TEST(SimplificationComparison, PlanarModelBeatsQuadricDecimationAtEqualTriangles) {
#ifndef FACET_HAVE_MESHOPTIMIZER
  GTEST_SKIP() << "meshoptimizer not installed";
#else
  const sensor::RoomConfig config;
  const testing::GroundTruthFrame f =
      testing::Simulate(sensor::MakeRoom(config), sensor::RoomPath(config, 1)[0], sensor::Sr3000Camera());
  const OutlineResult outlines = ExtractOutlines(f.cloud, f.labels, f.planes);
  const auto polygons = outlines.AllPolygons();
  const TriangleMesh ours = BuildModelMesh(polygons);
  const TriangleMesh raw = MeshOrganized(f.cloud);
  ASSERT_GT(raw.triangles.size(), 10 * ours.triangles.size());
  std::vector<unsigned int> indices;
  for (const auto& t : raw.triangles) indices.insert(indices.end(), t.begin(), t.end());
  std::vector<unsigned int> out(indices.size());
  const std::size_t n = meshopt_simplify(out.data(), indices.data(), indices.size(), raw.vertices.points[0].data(),
                                         raw.vertices.size(), sizeof(Eigen::Vector3f), 3 * ours.triangles.size(),
                                         1e30f, 0, nullptr);
  TriangleMesh decimated;
  decimated.vertices = raw.vertices;
  for (std::size_t i = 0; i + 2 < n; i += 3) decimated.triangles.push_back({out[i], out[i + 1], out[i + 2]});
  // meshopt_simplify reaches the target up to a triangle or two (it may also stop above it where
  // borders constrain it, which favours it).
  EXPECT_GE(decimated.triangles.size() + 3, ours.triangles.size());
  std::vector<Eigen::Vector3d> points;  // every valid point on a ground-truth plane
  for (std::size_t i = 0; i < f.cloud.size(); ++i)
    if (f.labels[i] != 0) points.push_back(f.cloud.points[i].cast<double>());
  const double ours_rms = Rms(DistancesToMesh(points, ours));
  const double theirs_rms = Rms(DistancesToMesh(points, decimated));
  RecordProperty("triangles_ours", static_cast<int>(ours.triangles.size()));
  RecordProperty("triangles_quadric", static_cast<int>(decimated.triangles.size()));
  RecordProperty("rms_ours_mm", static_cast<int>(std::lround(ours_rms * 1000)));
  RecordProperty("rms_quadric_mm", static_cast<int>(std::lround(theirs_rms * 1000)));
  EXPECT_LT(ours_rms, theirs_rms);
#endif
}

}  // namespace
}  // namespace facet::polygon
