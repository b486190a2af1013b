// The octree (cube) mesh of the refined, axis-aligned simulated room (seed 003 fig. 4).
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "facet/semantic/cube_mesh.hpp"
#include "room_support.hpp"

namespace facet::semantic {
namespace {

struct AlignedRoom {
  testing::ScannedScene scanned;
  RefineResult refined;                            ///< planes rotated into the aligned frame
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  std::vector<std::vector<Eigen::Vector3d>> points;  ///< per refined plane, aligned
};

AlignedRoom RefinedAlignedRoom(const sensor::Scene& room) {
  AlignedRoom a;
  a.scanned = testing::TwoRoomScans(room);
  const LabellingResult labels = LabelPlanes(DefaultKnowledge(), a.scanned.scene.planes);
  RefineConfig c;
  c.wildcard_id = DefaultKnowledge().WildcardId();
  a.refined = RefineModel(ModelPlanes(a.scanned.scene, labels.labellings.at(0).labels), c);
  a.rotation = AxisAlignment(a.refined.planes, c.relations.up, c.relations.orientation_tol_deg, c.wildcard_id);
  a.refined.planes = Rotate(a.refined.planes, a.rotation);
  a.points = ModelPlanePoints(a.scanned.scene, a.refined.planes, a.rotation);
  return a;
}

// The ground-truth plane id (room: 1 floor, 2 ceiling, 3..6 walls) of a refined plane: its members' majority.
std::uint32_t TruthOf(const AlignedRoom& a, const ModelPlane& p) {
  std::map<std::uint32_t, std::size_t> votes;
  for (const std::size_t k : p.members) votes[a.scanned.truth[k]] += a.scanned.scene.planes[k].points;
  return std::max_element(votes.begin(), votes.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
}

TEST(CubeMesh, RefinedRoomWallsAreCoveredByCubesOnTheirPlanes) {
  const AlignedRoom a = RefinedAlignedRoom(sensor::MakeRoom({}));
  const CubeMeshConfig config;
  const CubeMeshResult r = BuildCubeMesh(a.refined.planes, a.points, DefaultKnowledge().WildcardId(), config);
  ASSERT_EQ(r.status, CubeMeshStatus::kOk);
  r.mesh.CheckConsistent();
  EXPECT_EQ(r.mesh.triangles.size(), 2 * r.quads);
  EXPECT_GT(r.cubes, 0u);
  EXPECT_LE(r.cubes, r.quads);
  // Every vertex lies within cube/2 of the refined plane its triangle belongs to.
  double worst = 0.0;
  for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t)
    for (const std::uint32_t v : r.mesh.triangles[t]) {
      const Plane& plane = a.refined.planes[r.mesh.triangle_labels[t] - 1].plane;
      worst = std::max(worst, std::abs(plane.SignedDistance(r.mesh.vertices.points[v].cast<double>())));
    }
  EXPECT_LT(worst, 0.5 * config.cube_m);
  // Walls: true area (room 6 x 4 x 2.6 m, minus the 0.9 x 2 m door gap and the 1.5 x 0.8 m window).
  const std::map<std::uint32_t, double> truth_area{{3, 4.0 * 2.6}, {4, 4.0 * 2.6 - 0.9 * 2.0},
                                                   {5, 6.0 * 2.6}, {6, 6.0 * 2.6 - 1.5 * 0.8}};
  std::map<std::uint32_t, double> area;
  for (std::size_t k = 0; k < a.refined.planes.size(); ++k)
    if (DefaultKnowledge().LabelName(a.refined.planes[k].label) == "wall")
      area[TruthOf(a, a.refined.planes[k])] += MeshArea(r.mesh, static_cast<std::uint32_t>(k + 1));
  // Tolerance: a one-cube band along the wall's outline (perimeter incl. the door notch): half a
  // cube because cells are taken by their centres, half a cube for where the outline runs between
  // the last point and the true edge (and the second scan's few cm of misregistration).
  const std::map<std::uint32_t, double> truth_perimeter{{3, 2 * (4.0 + 2.6)}, {4, 2 * (4.0 + 2.6) + 2 * 2.0},
                                                        {5, 2 * (6.0 + 2.6)}, {6, 2 * (6.0 + 2.6) + 2 * (1.5 + 0.8)}};
  for (const auto& [id, want] : truth_area) {
    const double tol = truth_perimeter.at(id) * config.cube_m;
    EXPECT_LE(area[id], want + tol) << "wall " << id;  // no area beyond the wall
    // Walls 3 and 4 are seen whole by the two scans; 5 and 6 have gaps where neither scan looked
    // (the pitching scanner's blind cone and clutter shadows), checked by the coverage below.
    if (id == 3 || id == 4) {
      EXPECT_GE(area[id], want - tol) << "wall " << id;
    }
  }
  // Coverage: the cell of (almost) every wall point is meshed. Points outside the outline are only
  // the simplification's cut corners and stray points.
  for (std::size_t k = 0; k < a.refined.planes.size(); ++k) {
    if (DefaultKnowledge().LabelName(a.refined.planes[k].label) != "wall") continue;
    int axis = 0;
    a.refined.planes[k].plane.normal.cwiseAbs().maxCoeff(&axis);
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    const auto cell = [&](const Eigen::Vector3d& p) {
      return std::pair<long, long>(static_cast<long>(std::floor(p[b] / config.cube_m)),
                                   static_cast<long>(std::floor(p[c] / config.cube_m)));
    };
    std::set<std::pair<long, long>> meshed;
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
      if (r.mesh.triangle_labels[t] != k + 1) continue;
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const std::uint32_t v : r.mesh.triangles[t]) centre += r.mesh.vertices.points[v].cast<double>() / 3.0;
      meshed.insert(cell(centre));
    }
    std::size_t near = 0, covered = 0;
    for (const Eigen::Vector3d& p : a.points[k]) {
      if (std::abs(a.refined.planes[k].plane.SignedDistance(p)) > config.max_distance_m) continue;
      ++near;
      covered += meshed.count(cell(p));
    }
    EXPECT_GT(static_cast<double>(covered), 0.99 * static_cast<double>(near)) << "plane " << k;
  }
}

TEST(CubeMesh, BadInput) {
  const std::vector<ModelPlane> none;
  EXPECT_EQ(BuildCubeMesh(none, {}, 4).status, CubeMeshStatus::kEmpty);
  ModelPlane p;
  p.members = {0};
  EXPECT_THROW(BuildCubeMesh({p}, {}, 4), std::invalid_argument);  // no point set for the plane
  CubeMeshConfig bad;
  bad.cube_m = 0.0;
  EXPECT_THROW(BuildCubeMesh({p}, {{}}, 4, bad), std::invalid_argument);
  // A plane whose points spread over kilometres: skipped with a status, no huge allocation.
  std::vector<Eigen::Vector3d> far{{0, 0, 0}, {5000, 0, 0}, {0, 5000, 0}, {5000, 5000, 0}};
  CubeMeshConfig small;
  small.max_cells = 1000;
  EXPECT_EQ(BuildCubeMesh({p}, {far}, 4, small).status, CubeMeshStatus::kTooLarge);
}

}  // namespace
}  // namespace facet::semantic
