#include <gtest/gtest.h>

#include "facet/sensor/ray_caster.hpp"
#include "facet/sensor/scenes.hpp"

namespace facet::sensor {
namespace {

TEST(RayCaster, HitsBackWallOfThreeWalls) {
  const RayCaster caster(MakeThreeWalls(ThreeWallsConfig{}));
  const Hit hit = caster.Cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 4.0, 1e-12);
  EXPECT_EQ(hit.labels.plane_id, 1u);
}

}  // namespace
}  // namespace facet::sensor
