// Doors that are only a gap in a wall: the simulated room's open door (and none when closed).
#include <gtest/gtest.h>

#include "facet/semantic/doors.hpp"
#include "room_support.hpp"

namespace facet::semantic {
namespace {

struct LabelledRoom {
  testing::ScannedScene scanned;
  std::vector<ModelPlane> planes;
};

LabelledRoom LabelRoom(const sensor::Scene& room) {
  LabelledRoom l;
  l.scanned = testing::TwoRoomScans(room);
  const LabellingResult labels = LabelPlanes(DefaultKnowledge(), l.scanned.scene.planes);
  l.planes = ModelPlanes(l.scanned.scene, labels.labellings.at(0).labels);
  return l;
}

std::vector<Door> Doors(const LabelledRoom& l, const DoorConfig& config = {}) {
  const Knowledge& k = DefaultKnowledge();
  return FindDoorGaps(l.planes, l.scanned.scene.points, static_cast<std::size_t>(k.LabelId("wall")), static_cast<std::size_t>(k.LabelId("floor")),
                      Eigen::Vector3d::UnitZ(), config);
}

// The room's door (x = 6 m wall, centre y = 2 m, 0.9 x 2.0 m) on the unrefined planes of the two
// scans, as `facet label` sees them. The window hole of the y = 4 m wall is not a door.
TEST(DoorGaps, OpenDoorOfTheRoomIsFound) {
  const LabelledRoom l = LabelRoom(sensor::MakeRoom({}));
  const std::vector<Door> doors = Doors(l);
  ASSERT_EQ(doors.size(), 1u);
  const Door& d = doors[0];
  EXPECT_EQ(l.scanned.truth[d.wall], 4u);  // the x = length wall
  const double cell = DoorConfig{}.cell_m;
  EXPECT_NEAR(d.width_m, 0.9, 2 * cell);   // the raster's columns: one cell at each side
  EXPECT_NEAR(d.height_m, 2.0, 2 * cell);
  EXPECT_LT((d.center - Eigen::Vector3d(6.0, 2.0, 1.0)).norm(), 0.1) << d.center.transpose();
  // The same gap is too narrow for a configured minimum width of 1 m.
  DoorConfig wide;
  wide.min_width_m = 1.0;
  EXPECT_TRUE(Doors(l, wide).empty());
}

// The same room with the door closed flush in its wall (one plane): no door gap.
TEST(DoorGaps, ClosedRoomHasNone) {
  sensor::Scene room = sensor::MakeRoom({});
  room.polygons[3] = sensor::MakeRectangle(Eigen::Vector3d(6.0, 0, 0), Eigen::Vector3d(0, 4.0, 0),
                                           Eigen::Vector3d(0, 0, 2.6), room.polygons[3].labels);
  const LabelledRoom l = LabelRoom(room);
  std::size_t walls = 0;
  for (const ModelPlane& p : l.planes) walls += DefaultKnowledge().LabelName(p.label) == "wall";
  EXPECT_GE(walls, 4u);
  EXPECT_TRUE(Doors(l).empty());
}

TEST(DoorGaps, BadInput) {
  const LabelledRoom l = LabelRoom(sensor::MakeRoom({}));
  const Knowledge& k = DefaultKnowledge();
  const auto wall = static_cast<std::size_t>(k.LabelId("wall"));
  // No floor label (here: asking for a label no plane has): no doors, no crash.
  EXPECT_TRUE(FindDoorGaps(l.planes, l.scanned.scene.points, wall, 99, Eigen::Vector3d::UnitZ()).empty());
  EXPECT_THROW(FindDoorGaps(l.planes, {}, wall, 0, Eigen::Vector3d::UnitZ()), std::invalid_argument);
  EXPECT_THROW(FindDoorGaps(l.planes, l.scanned.scene.points, wall, 0, Eigen::Vector3d(0, 0, 2)),
               std::invalid_argument);
  DoorConfig bad;
  bad.max_height_m = 1.0;  // below min_height_m
  EXPECT_THROW(FindDoorGaps(l.planes, l.scanned.scene.points, wall, 0, Eigen::Vector3d::UnitZ(), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace facet::semantic
