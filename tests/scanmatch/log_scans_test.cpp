#include "facet/scanmatch/log_scans.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace facet::scanmatch {
namespace {

TEST(LogScans, DropsNoReturnsNanAndSkipsTimeGoingBack) {
  io::CarmenLog log;
  LaserScan2D s;
  s.angle_min_rad = -1.0;
  s.angle_increment_rad = 0.5;
  s.max_range_m = 50.0;
  s.ranges_m = {1.0f, std::nanf(""), 50.0f, 0.0f, 2.0f};
  s.timestamp_s = 1.0;
  log.scans.push_back(s);
  s.timestamp_s = 0.5;  // back in time
  log.scans.push_back(s);
  s.timestamp_s = 2.0;
  s.ranges_m.clear();  // zero-length scan
  log.scans.push_back(s);
  const LogScans out = PrepareLogScans(log);
  ASSERT_EQ(out.scans.size(), 2u);
  EXPECT_EQ(out.skipped_backwards, 1u);
  EXPECT_EQ(out.empty_scans, 1u);
  EXPECT_EQ(out.dropped_no_return, 1u);
  EXPECT_EQ(out.dropped_invalid, 2u);
  ASSERT_EQ(out.scans[0].points_robot.size(), 2u);
  EXPECT_NEAR(out.scans[0].points_robot[0].norm(), 1.0, 1e-6);
  EXPECT_EQ(out.times_s, (std::vector<double>{1.0, 2.0}));
}

}  // namespace
}  // namespace facet::scanmatch
