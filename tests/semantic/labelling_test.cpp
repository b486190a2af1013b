// The labelling solver on hand-made rooms, the nofeature minimum, ranking and bad input.
#include <gtest/gtest.h>

#include "facet/semantic/labelling.hpp"
#include "planes_support.hpp"

namespace facet::semantic {
namespace {

using testing::BoxRoom;
using testing::Names;
using testing::Obs;

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(), kZ = Eigen::Vector3d::UnitZ();

TEST(Labelling, BoxRoom) {
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), BoxRoom());
  ASSERT_EQ(r.status, LabellingStatus::kOk);
  ASSERT_EQ(r.labellings.size(), 1u);
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[0]),
            (std::vector<std::string>{"floor", "ceiling", "wall", "wall", "wall", "wall"}));
  EXPECT_EQ(r.labellings[0].wildcards, 0u);
  EXPECT_EQ(r.equally_good, 1u);
}

TEST(Labelling, ClosedAndOpenDoorsAndClutter) {
  std::vector<PlaneObservation> planes = BoxRoom();
  planes.push_back(Obs(-kX, {5.9, 1.5, 1.0}, 900, 2.0, 0.9));                           // 6: closed door leaf
  planes.push_back(Obs(Eigen::Vector3d(1, 1, 0).normalized(), {1, 3, 1.0}, 700, 2.0, 0.9));  // 7: open door, 45°
  planes.push_back(Obs(kZ, {1.5, 0.8, 0.6}, 300, 0, 0.6));                              // 8: box top
  planes.push_back(Obs(kX, {1.8, 0.8, 0.3}, 250, 0.6, 0.6));                            // 9: box side
  planes.push_back(Obs(Eigen::Vector3d(0, 1, 1).normalized(), {2, 2, 1.5}, 200, 1, 1));  // 10: slanted board
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), planes);
  ASSERT_EQ(r.status, LabellingStatus::kOk);
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[0]),
            (std::vector<std::string>{"floor", "ceiling", "wall", "wall", "wall", "wall", "door", "door", "nofeature",
                                      "nofeature", "nofeature"}));
  EXPECT_EQ(r.labellings[0].wildcards, 3u);
  EXPECT_EQ(r.labellings[0].wildcard_points, 750u);
}

TEST(Labelling, FewestNofeatureAndRanking) {
  // Two large vertical planes 30° apart cannot both be walls (walls are parallel or orthogonal),
  // and neither is door-sized: one must be nofeature. Both choices are equally few; the one that
  // drops fewer points ranks first.
  std::vector<PlaneObservation> planes = BoxRoom();
  planes.resize(2);
  planes.push_back(Obs(kX, {0, 2, 1.3}, 5000, 2.6, 4));
  planes.push_back(Obs(Eigen::Vector3d(std::cos(0.5236), std::sin(0.5236), 0), {4, 2, 1.3}, 3000, 2.6, 4));
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), planes);
  ASSERT_EQ(r.status, LabellingStatus::kAmbiguous);
  ASSERT_EQ(r.equally_good, 2u);
  ASSERT_EQ(r.labellings.size(), 2u);
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[0]), (std::vector<std::string>{"floor", "ceiling", "wall", "nofeature"}));
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[1]), (std::vector<std::string>{"floor", "ceiling", "nofeature", "wall"}));
  EXPECT_LT(r.labellings[0].wildcard_points, r.labellings[1].wildcard_points);
}

TEST(Labelling, WildcardCostInPoints) {
  // A large floor and two small horizontal planes 0.3 m higher, with a wall and a ceiling: the floor and the two
  // small planes cannot all be floor (floors are at equal height). Counting planes (the paper)
  // drops the large floor; counting points drops the two small planes.
  const std::vector<PlaneObservation> planes = {Obs(kZ, {3, 2, 0}, 15000, 0, 5), Obs(kZ, {1, 1, 0.3}, 800, 0, 1.2),
                                                Obs(kZ, {1, 2, 0.3}, 400, 0, 1.1), Obs(kX, {0, 2, 1.3}, 8000, 2.6, 4),
                                                Obs(-kZ, {3, 2, 2.6}, 12000, 0, 5)};
  const LabellingResult by_planes = LabelPlanes(DefaultKnowledge(), planes);
  ASSERT_FALSE(by_planes.labellings.empty());
  EXPECT_EQ(Names(DefaultKnowledge(), by_planes.labellings[0]),
            (std::vector<std::string>{"nofeature", "floor", "floor", "wall", "ceiling"}));
  LabellingConfig c;
  c.cost = WildcardCost::kPoints;
  const LabellingResult by_points = LabelPlanes(DefaultKnowledge(), planes, {}, c);
  ASSERT_EQ(by_points.status, LabellingStatus::kOk);
  EXPECT_EQ(Names(DefaultKnowledge(), by_points.labellings[0]),
            (std::vector<std::string>{"floor", "nofeature", "nofeature", "wall", "ceiling"}));
  EXPECT_EQ(by_points.labellings[0].wildcards, 2u);
  EXPECT_EQ(by_points.labellings[0].wildcard_points, 1200u);
}

TEST(Labelling, ZeroPlanes) {
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), {});
  EXPECT_EQ(r.status, LabellingStatus::kNoPlanes);
  EXPECT_TRUE(r.labellings.empty());
}

TEST(Labelling, OnePlaneIsAmbiguousFloorOrCeiling) {
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), {Obs(kZ, {0, 0, 0}, 1000, 0, 5)});
  ASSERT_EQ(r.status, LabellingStatus::kAmbiguous);
  ASSERT_EQ(r.labellings.size(), 2u);
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[0]), std::vector<std::string>{"floor"});
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[1]), std::vector<std::string>{"ceiling"});
}

TEST(Labelling, ParallelPlanesAtTheSameHeight) {
  // Two horizontal planes at one height and nothing else: floor+floor or ceiling+ceiling, never
  // one of each (a ceiling must be above the floor).
  const LabellingResult r =
      LabelPlanes(DefaultKnowledge(), {Obs(kZ, {0, 0, 1}, 1000, 0, 5), Obs(kZ, {3, 0, 1.05}, 800, 0, 5)});
  ASSERT_EQ(r.status, LabellingStatus::kAmbiguous);
  ASSERT_EQ(r.equally_good, 2u);
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[0]), (std::vector<std::string>{"floor", "floor"}));
  EXPECT_EQ(Names(DefaultKnowledge(), r.labellings[1]), (std::vector<std::string>{"ceiling", "ceiling"}));
  // Two walls in the same place are fine too; with a floor under them the labelling is unique.
  const LabellingResult w = LabelPlanes(DefaultKnowledge(), {Obs(kX, {0, 0, 1.3}, 1000, 2.6, 3),
                                                             Obs(kX, {0, 0, 1.3}, 1000, 2.6, 3),
                                                             Obs(kZ, {1, 0, 0}, 1000, 0, 3)});
  ASSERT_EQ(w.status, LabellingStatus::kOk);
  EXPECT_EQ(Names(DefaultKnowledge(), w.labellings[0]), (std::vector<std::string>{"wall", "wall", "floor"}));
}

TEST(Labelling, SearchIsBounded) {
  // 200 random planes with a tiny node budget: a status, quickly, never a hang.
  LabellingConfig c;
  c.max_nodes = 1000;
  const LabellingResult r = LabelPlanes(DefaultKnowledge(), testing::RandomPlanes(200, 7), {}, c);
  EXPECT_EQ(r.status, LabellingStatus::kSearchLimit);
  EXPECT_LE(r.nodes, c.max_nodes + 1);
  c.max_planes = 100;
  EXPECT_EQ(LabelPlanes(DefaultKnowledge(), testing::RandomPlanes(101, 7), {}, c).status,
            LabellingStatus::kTooManyPlanes);
}

TEST(Labelling, WithoutWildcardAnInconsistentSceneIsReported) {
  const Knowledge k = ParseKnowledge(
      "label(floor). label(ceiling). horizontal(floor). horizontal(ceiling).\n"
      "above(ceiling, floor). under(floor, ceiling).\n",
      "strict.pl");
  // A slanted plane has no admissible label and no wildcard can take it.
  const LabellingResult r = LabelPlanes(k, {Obs(Eigen::Vector3d(1, 0, 1).normalized(), {0, 0, 1}, 100, 1, 1)});
  EXPECT_EQ(r.status, LabellingStatus::kInconsistent);
  EXPECT_TRUE(r.labellings.empty());
}

TEST(Labelling, EveryReturnedLabellingSatisfiesTheTables) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const std::vector<PlaneObservation> planes = testing::RandomPlanes(9, seed);
    const CompiledRelations rel = CompileRelations(planes, {});
    const LabellingResult r = SolveLabelling(DefaultKnowledge(), rel, planes);
    ASSERT_FALSE(r.labellings.empty());
    const ConstraintTables t = BuildTables(DefaultKnowledge(), rel);
    const std::size_t w = DefaultKnowledge().WildcardId();
    for (const Labelling& l : r.labellings) {
      EXPECT_EQ(l.wildcards, r.labellings[0].wildcards);
      for (std::size_t i = 0; i < planes.size(); ++i) {
        if (l.labels[i] == w) continue;
        EXPECT_TRUE((t.unary[i] >> l.labels[i]) & 1U);
        for (std::size_t j = 0; j < planes.size(); ++j) {
          if (j == i || l.labels[j] == w) continue;
          EXPECT_TRUE((t.pair[(i * t.n + j) * t.labels + l.labels[i]] >> l.labels[j]) & 1U);
        }
      }
    }
  }
}

TEST(Relations, Tolerances) {
  RelationConfig c;
  const Plane floor = Plane::FromPointNormal({0, 0, 0}, kZ);
  const Plane tilted9 = Plane::FromPointNormal({0, 0, 0}, Eigen::Vector3d(std::sin(0.157), 0, std::cos(0.157)));
  const Plane tilted12 = Plane::FromPointNormal({0, 0, 0}, Eigen::Vector3d(std::sin(0.21), 0, std::cos(0.21)));
  EXPECT_EQ(Angle(floor, tilted9, c), Relation::kParallel);   // 9.0° ≤ 10°
  EXPECT_EQ(Angle(floor, tilted12, c), Relation::kOblique);   // 12.0°
  EXPECT_EQ(Orientation(tilted9, c), Relation::kHorizontal);
  EXPECT_EQ(Orientation(tilted12, c), Relation::kSlanted);
  EXPECT_EQ(Angle(floor, Plane::FromPointNormal({0, 0, 0}, kX), c), Relation::kOrthogonal);
  EXPECT_EQ(Height(Obs(kZ, {0, 0, 0.14}, 1, 0, 1), Obs(kZ, {0, 0, 0}, 1, 0, 1), c), Relation::kEqualHeight);
  EXPECT_EQ(Height(Obs(kZ, {0, 0, 0.16}, 1, 0, 1), Obs(kZ, {0, 0, 0}, 1, 0, 1), c), Relation::kAbove);
  EXPECT_EQ(Height(Obs(kZ, {0, 0, -0.16}, 1, 0, 1), Obs(kZ, {0, 0, 0}, 1, 0, 1), c), Relation::kUnder);
  EXPECT_EQ(Size(Obs(kX, {0, 0, 1}, 1, 2.0, 0.9), c), Relation::kDoorSize);
  EXPECT_EQ(Size(Obs(kX, {0, 0, 1}, 1, 2.6, 0.9), c), Relation::kLarge);
  EXPECT_EQ(Size(Obs(kX, {0, 0, 1}, 1, 0.6, 3.0), c), Relation::kSmall);
  PlaneObservation no_extent = Obs(kX, {0, 0, 1}, 1, 0, 0);
  no_extent.extent.reset();
  EXPECT_FALSE(Size(no_extent, c).has_value());
  // An up axis along y (3DTK scans).
  c.up = kY;
  EXPECT_EQ(Orientation(Plane::FromPointNormal({0, 0, 0}, kY), c), Relation::kHorizontal);
  c.angle_tol_deg = 50;
  EXPECT_THROW(Validate(c), std::invalid_argument);
}

TEST(Relations, ExtentOfPoints) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 40; ++j) pts.emplace_back(2.0, 0.045 * i, 0.05 * j);  // a 0.9 × 2.0 m door in x = 2
  const auto e = MeasureExtent(Plane::FromPointNormal({2, 0, 0}, kX), pts, {});
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->up_m, 2.0, 0.05);
  EXPECT_NEAR(e->side_m, 0.9, 0.02);
  EXPECT_FALSE(MeasureExtent(Plane{}, {{0, 0, 0}, {1, 0, 0}}, {}).has_value());
}

}  // namespace
}  // namespace facet::semantic
