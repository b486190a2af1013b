#include "facet/io/carmen.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "support/format_error.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using facet::testing::ExpectFormatError;

struct LogFacts {
  const char* log;
  std::size_t scans, beams;
  double max_range;
  double x, y, theta, stamp;  // first FLASER pose and time stamp
};

// PROVENANCE table of radish-carmen-corrected-2d-laser; first poses read off the logs.
constexpr LogFacts kLogs[] = {
    {"intel", 910, 180, 81.83, 0.600266, -0.0320327, -0.354665, 32.9068},
    {"aces", 440, 180, 50.0, 0.89706, -0.180771, -0.454003, 21.0199},
    {"csail", 406, 361, 50.0, 0.154, 0.068, 0.562729, 1.13486e9},  // PARAM robot_front_laser_max 50
    // fhw saturates at 51.05 (607 readings) and 51.1 (40): both are no-returns.
    {"fhw", 488, 180, 51.05, 1.00539, 0.140117, 0.129187, 180.03},
    {"freiburg-101", 292, 360, 80.99, 0.108623, -0.0344101, 0.552197, 158.415},
    // orebro saturates at 32.759 (33), 32.763 (465), 32.765 (7) and 32.767 (463).
    {"orebro", 237, 181, 32.759, 0.255856, 0.0163473, 0.618883, 0.0},
};

TEST(Carmen, RealLogsMatchProvenance) {
  for (const LogFacts& f : kLogs) {
    FACET_REQUIRE_SHARED(
        path, std::string("radish-carmen-corrected-2d-laser/data/carmen/") + f.log + "-corrected.log.gz");
    const CarmenLog log = ReadCarmenLog(path);
    ASSERT_EQ(log.scans.size(), f.scans) << f.log;
    const LaserScan2D& s = log.scans.front();
    EXPECT_EQ(s.size(), f.beams) << f.log;
    EXPECT_NEAR(s.robot_pose.x, f.x, 1e-9) << f.log;
    EXPECT_NEAR(s.robot_pose.y, f.y, 1e-9) << f.log;
    EXPECT_NEAR(s.robot_pose.theta, f.theta, 1e-9) << f.log;
    EXPECT_NEAR(s.timestamp_s, f.stamp, 1e-4 * std::max(1.0, f.stamp)) << f.log;
    EXPECT_NEAR(s.max_range_m, f.max_range, 1e-4) << f.log;
    EXPECT_NEAR(s.angle_min_rad, -std::numbers::pi / 2, 1e-12);
    const double fov =
        s.angle_increment_rad * static_cast<double>(f.beams == 181 || f.beams == 361 ? f.beams - 1 : f.beams);
    EXPECT_NEAR(fov, std::numbers::pi, 1e-12);
    std::size_t returns = 0, beams = 0;
    for (const LaserScan2D& scan : log.scans) {
      ASSERT_EQ(scan.size(), f.beams);
      for (std::size_t i = 0; i < scan.size(); ++i) returns += scan.IsReturn(i) ? 1 : 0;
      beams += scan.size();
    }
    EXPECT_LT(returns, beams) << f.log << ": max-range readings must be no-returns";
    EXPECT_GT(returns, beams / 2) << f.log;
    EXPECT_EQ(log.skipped_messages, f.scans) << f.log;  // one NEFF line per scan
  }
}

TEST(Carmen, IntelOdometryAndParams) {
  FACET_REQUIRE_SHARED(path, "radish-carmen-corrected-2d-laser/data/carmen/intel-corrected.log.gz");
  const CarmenLog log = ReadCarmenLog(path);
  EXPECT_EQ(log.odometry.size(), 14541u);
  EXPECT_EQ(log.params.size(), 2u);
  EXPECT_EQ(log.params.at("robot_frontlaser_offset"), "0.0");
  EXPECT_NEAR(log.odometry[2].timestamp_s, 0.204947, 1e-9);
  // The corrected poses equal their odometry fields in these GMapping logs.
  for (const LaserScan2D& s : log.scans) ASSERT_EQ(s.robot_pose.x, s.odometry_pose.x);
}

TEST(Carmen, FlaserConventionsAndOffset) {
  const CarmenLog log = ParseCarmenLog(
      "# c\nPARAM robot_frontlaser_offset -0.04 nohost 0\nFLASER 5 1 2 50 50 50 1 2 0.5 1.1 2.1 0.6 7.5 h "
      "7.5\nNEFF 3\n",
      "mem.log");
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan2D& s = log.scans[0];
  EXPECT_EQ(s.max_range_m, 50.0);  // no PARAM: the largest reading, recurring as saturation does
  EXPECT_FALSE(s.IsReturn(2));
  EXPECT_FALSE(s.IsReturn(4));
  EXPECT_TRUE(s.IsReturn(0));
  EXPECT_EQ(s.laser_offset.x, -0.04);
  EXPECT_NEAR(s.angle_increment_rad, std::numbers::pi / 5, 1e-15);
  EXPECT_EQ(s.odometry_pose.x, 1.1);
  EXPECT_EQ(s.timestamp_s, 7.5);
  EXPECT_EQ(log.skipped_messages, 1u);
}

TEST(Carmen, LargestReadingSeenOnceIsARealReturn) {
  // No PARAM and no saturated beam: the far wall at 12.5 m is a measurement, not "no return".
  const CarmenLog log =
      ParseCarmenLog("FLASER 4 1 2 12.5 3 0 0 0 0 0 0 1 h 1\nFLASER 4 1 2 4 3 0 0 0 0 0 0 2 h 2\n", "mem.log");
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_GT(log.scans[0].max_range_m, 12.5);
  EXPECT_TRUE(log.scans[0].IsReturn(2));
}

CarmenLog SyntheticLog() {
  CarmenLog log;
  log.params["robot_use_laser"] = "on";
  for (int k = 0; k < 3; ++k) {
    LaserScan2D s;
    s.timestamp_s = 1.0 + k;
    const std::size_t n = k == 2 ? 100 : 361;
    s.angle_min_rad = k == 2 ? -1.0 : -std::numbers::pi / 2;
    s.angle_increment_rad = k == 2 ? 0.02 : std::numbers::pi / 360;
    s.max_range_m = k == 2 ? 30.0 : 81.91;
    for (std::size_t i = 0; i < n; ++i)
      s.ranges_m.push_back(i % 17 == 0 ? static_cast<float>(s.max_range_m)
                                       : 0.01f * static_cast<float>(i + k));
    s.robot_pose = Pose2(1.5 * k, -0.25 * k, 0.1 * k);
    s.odometry_pose = k == 2 ? s.robot_pose : Pose2(1.5 * k + 0.01, 0, 0.2);
    s.laser_offset = k == 2 ? Pose2(0.1, 0.05, 0.02) : Pose2();
    log.scans.push_back(s);
  }
  for (int k = 0; k < 5; ++k) log.odometry.push_back({0.5 * k, Pose2(0.1 * k, 0.2, -0.3), 0.25, -0.125});
  return log;
}

TEST(Carmen, WriteReadRoundTripPlainAndGzip) {
  const CarmenLog log = SyntheticLog();
  const auto dir = facet::testing::ScratchDir();
  for (const char* file : {"sim.log", "sim.log.gz"}) {
    WriteCarmenLog(dir / file, log);
    const CarmenLog back = ReadCarmenLog(dir / file);
    ASSERT_EQ(back.scans.size(), 3u) << file;
    ASSERT_EQ(back.odometry.size(), 5u);
    for (std::size_t k = 0; k < 3; ++k) {
      const LaserScan2D &a = log.scans[k], &b = back.scans[k];
      EXPECT_EQ(a.ranges_m, b.ranges_m);
      EXPECT_EQ(a.timestamp_s, b.timestamp_s);
      EXPECT_EQ(a.max_range_m, b.max_range_m);
      EXPECT_NEAR(a.angle_min_rad, b.angle_min_rad, 1e-15);
      EXPECT_NEAR(a.angle_increment_rad, b.angle_increment_rad, 1e-15);
      EXPECT_EQ(a.robot_pose.x, b.robot_pose.x);
      EXPECT_EQ(a.robot_pose.theta, b.robot_pose.theta);
      EXPECT_EQ(a.odometry_pose.x, b.odometry_pose.x);
      EXPECT_NEAR(a.laser_offset.x, b.laser_offset.x, 1e-12);
      EXPECT_NEAR(a.laser_offset.y, b.laser_offset.y, 1e-12);
      EXPECT_NEAR(a.laser_offset.theta, b.laser_offset.theta, 1e-12);
    }
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_EQ(back.odometry[k].timestamp_s, log.odometry[k].timestamp_s);
      EXPECT_EQ(back.odometry[k].pose.x, log.odometry[k].pose.x);
      EXPECT_EQ(back.odometry[k].velocity_mps, 0.25);
      EXPECT_EQ(back.odometry[k].turn_rate_radps, -0.125);
    }
    EXPECT_EQ(back.params.at("robot_use_laser"), "on");
    EXPECT_EQ(back.params.at("robot_front_laser_max"), "81.91");
  }
  // The .gz file really is gzip, and its magic (not its name) is what the reader goes by.
  const std::string gz = ReadWholeFile(dir / "sim.log.gz");
  ASSERT_TRUE(IsGzip(gz));
  WriteFileAtomically(dir / "renamed.log", gz);
  EXPECT_EQ(ReadCarmenLog(dir / "renamed.log").scans.size(), 3u);
}

TEST(Carmen, BadLinesNameFileAndLine) {
  ExpectFormatError([] { ParseCarmenLog("ODOM 0 0 0 0 0 0 1 h 1\nFLASER 1000 1 2 3\n", "bad.log"); },
                    "bad.log", ":2: line declares 1000 readings");
  ExpectFormatError([] { ParseCarmenLog("FLASER -3 1 2 3 4 5 6 7 8 9 10\n", "bad.log"); }, "bad.log", ":1:");
  ExpectFormatError([] { ParseCarmenLog("FLASER 2 1 x 0 0 0 0 0 0 1 h 1\n", "bad.log"); }, "bad.log", "'x'");
  ExpectFormatError([] { ParseCarmenLog("FLASER 2 1 1 0 nan 0 0 0 0 1 h 1\n", "bad.log"); }, "bad.log",
                    "not finite");
  ExpectFormatError([] { ParseCarmenLog("\n\nODOM 1 2 3\n", "bad.log"); }, "bad.log", ":3: ODOM");
  ExpectFormatError([] { ParseCarmenLog("PARAM lonely\n", "bad.log"); }, "bad.log", ":1: PARAM");
  ExpectFormatError([] { ParseCarmenLog("ROBOTLASER1 0 -1 2 0.1 30 0.01 0 2 1 1 5 1 2\n", "bad.log"); },
                    "bad.log", "readings");
  ExpectFormatError([] { ParseCarmenLog("PARAM robot_front_laser_max -5 h 0\n", "bad.log"); }, "bad.log",
                    "robot_front_laser_max");
}

TEST(Carmen, BrokenGzipAndZipBomb) {
  const std::string text = EncodeCarmenLog(SyntheticLog());
  const std::string gz = CompressGzip(text);
  EXPECT_EQ(DecompressGzip(gz, "ok.gz"), text);
  EXPECT_EQ(DecompressGzip(gz + gz, "two.gz"), text + text);  // concatenated members
  ExpectFormatError([&] { DecodeCarmenLog(gz.substr(0, gz.size() / 2), "cut.log.gz"); }, "cut.log.gz",
                    "truncated");
  std::string corrupt = gz;
  for (std::size_t i = 20; i < 40; ++i) corrupt[i] = static_cast<char>(~corrupt[i]);
  ExpectFormatError([&] { DecodeCarmenLog(corrupt, "corrupt.log.gz"); }, "corrupt.log.gz", "gzip");
  ExpectFormatError([&] { DecodeCarmenLog(gz + "junk", "junk.log.gz"); }, "junk.log.gz", "junk");
  // 8 MiB of zeros compress to ~8 KiB; a 1 MiB cap stops the inflate early.
  const std::string bomb = CompressGzip(std::string(8u << 20, '\0'));
  EXPECT_LT(bomb.size(), 20000u);
  ExpectFormatError([&] { DecodeCarmenLog(bomb, "bomb.log.gz", 1u << 20); }, "bomb.log.gz", "limit");
}

}  // namespace
}  // namespace facet::io
