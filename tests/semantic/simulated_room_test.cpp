// Seed 003 on the simulator's room: two 360° laser scans, the second registered slightly wrong;
// labels per ground-truth plane, then refinement.
#include <gtest/gtest.h>

#include <map>

#include "room_support.hpp"

namespace facet::semantic {
namespace {

// Room plane ids (scenes.hpp): 1 floor, 2 ceiling, 3..6 walls, 7..18 box and table.
std::string ExpectedLabel(std::uint32_t truth) {
  if (truth == 1) return "floor";
  if (truth == 2) return "ceiling";
  if (truth >= 3 && truth <= 6) return "wall";
  return "nofeature";
}

TEST(SimulatedRoom, LabelsEveryArchitecturalPlane) {
  const testing::ScannedScene s = testing::TwoRoomScans();
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), s.scene.planes);
  ASSERT_FALSE(r.labellings.empty()) << ToString(r.status);
  const Labelling& best = r.labellings[0];
  std::size_t architectural = 0;
  for (std::size_t k = 0; k < s.truth.size(); ++k) {
    const std::string got = DefaultKnowledge().LabelName(best.labels[k]);
    const std::string want = ExpectedLabel(s.truth[k]);
    if (want != "nofeature") ++architectural;
    EXPECT_EQ(got, want) << "plane " << k << " (truth " << s.truth[k] << ", " << s.scene.planes[k].points
                         << " points, extent " << s.scene.planes[k].extent->up_m << " x "
                         << s.scene.planes[k].extent->side_m << ")";
  }
  EXPECT_GE(architectural, 8u);  // floor, ceiling and walls of both scans
}

// The walls, floor and ceiling of both scans merge into the room's planes; after refinement the
// constraints hold within 0.1° and the points fit about as well as the unconstrained fit.
TEST(SimulatedRoom, RefinementEnforcesTheConstraints) {
  const testing::ScannedScene s = testing::TwoRoomScans();
  const LabellingResult labels = LabelPlanes(DefaultKnowledge(), s.scene.planes);
  ASSERT_FALSE(labels.labellings.empty());
  const std::vector<ModelPlane> planes = ModelPlanes(s.scene, labels.labellings[0].labels);
  RefineConfig c;
  c.wildcard_id = DefaultKnowledge().WildcardId();
  std::map<Optimizer, RefineResult> results;
  for (const Optimizer o : {Optimizer::kPowell, Optimizer::kSimplex, Optimizer::kLevenbergMarquardt}) {
    c.optimizer = o;
    results[o] = RefineModel(planes, c);
  }
  const RefineResult& lm = results[Optimizer::kLevenbergMarquardt];
  ASSERT_EQ(lm.status, RefineStatus::kOk);
  std::size_t labelled = 0;
  for (const ModelPlane& p : lm.planes) labelled += p.label != c.wildcard_id;
  EXPECT_EQ(labelled, 6u);  // floor, ceiling and the four walls, each seen once or twice
  EXPECT_GT(lm.max_violation_before_deg, 0.3);  // the wrong registration tilts the second scan's planes
  EXPECT_LT(lm.max_violation_after_deg, 0.1);
  for (std::size_t i = 0; i < lm.planes.size(); ++i)
    for (std::size_t j = i + 1; j < lm.planes.size(); ++j) {
      if (lm.planes[i].label == c.wildcard_id || lm.planes[j].label == c.wildcard_id) continue;
      const double deg = std::acos(std::min(1.0, std::abs(lm.planes[i].plane.normal.dot(lm.planes[j].plane.normal)))) * 180 / 3.14159265358979;
      EXPECT_TRUE(deg < 0.1 || std::abs(deg - 90) < 0.1) << i << " " << j << ": " << deg << "°";
    }
  EXPECT_LT(lm.rms_after_m, 1.05 * lm.rms_before_m);  // the constraints cost almost no fit
  EXPECT_LT(lm.rms_after_m, 0.03);
  for (const auto& [o, r] : results) {
    EXPECT_LT(r.energy_after, r.energy_before) << ToString(o);
    EXPECT_GT(r.evaluations, 0u) << ToString(o);
    EXPECT_LE(lm.energy_after, r.energy_after * (1 + 1e-9)) << ToString(o);
  }
}

}  // namespace
}  // namespace facet::semantic

namespace facet::semantic {
namespace {

// The corridor's closed doors (a leaf recessed 0.1 m into the wall, with jambs and lintel):
// the leaves are doors, the jambs and lintel small planes (nofeature), the rest as in a room.
TEST(SimulatedCorridor, ClosedDoorLeavesAreDoors) {
  const sensor::RayCaster caster(sensor::MakeCorridor({}));
  testing::ScannedScene s;
  const Pose3 at(Eigen::Quaterniond::Identity(), Eigen::Vector3d(15.0, 0.0, 1.2));
  testing::AddScan(caster, at, at, 21, {}, s);
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), s.scene.planes);
  ASSERT_FALSE(r.labellings.empty());
  std::size_t doors = 0;
  for (std::size_t k = 0; k < s.truth.size(); ++k) {
    const std::uint32_t t = s.truth[k];
    std::string want = t == 1 ? "floor" : t == 2 ? "ceiling" : t <= 6 ? "wall" : "nofeature";
    if (t >= 7 && (t - 7) % 4 == 0) want = "door";  // the first plane of each closed door is its leaf
    doors += want == "door";
    EXPECT_EQ(DefaultKnowledge().LabelName(r.labellings[0].labels[k]), want)
        << "plane " << k << " truth " << t << " extent " << s.scene.planes[k].extent->up_m << " x "
        << s.scene.planes[k].extent->side_m;
  }
  EXPECT_EQ(doors, 2u);  // both closed doors near x = 15 m
}

}  // namespace
}  // namespace facet::semantic
