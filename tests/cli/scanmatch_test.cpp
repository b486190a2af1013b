// `facet scanmatch` and `facet eval trajectory` through the binary: a simulated corridor log
// (FLASER poses = truth, ODOM = drifting simulated odometry) and hand-made bad logs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

std::vector<double> Stamps(const std::filesystem::path& tum) {
  std::ifstream in(tum);
  std::vector<double> t;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    double v;
    if (s >> v) t.push_back(v);
  }
  return t;
}

class ScanmatchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = ScratchDir();
    ASSERT_EQ(RunFacet("simulate --sensor laser2d --scene corridor --frames 80 -o " + dir_.string()).exit_code, 0);
  }
  static std::string Log() { return (dir_ / "scans.log").string(); }
  static inline std::filesystem::path dir_;
};

TEST_F(ScanmatchCli, BeatsTheOdometryItStartsFromAndWritesTheMap) {
  const std::string est = (dir_ / "est.txt").string(), odo = (dir_ / "odo.txt").string();
  const std::string map = (dir_ / "map.pgm").string();
  const std::string prior = " --odometry noisy --odometry-noise 5 --seed 3";
  const auto run = Json(RunFacet("scanmatch " + Log() + prior + " -o " + est + " --map " + map + " --json"));
  EXPECT_EQ(run["scans"], 80);
  EXPECT_GT(run["matched"].get<int>(), 70);
  Json(RunFacet("scanmatch " + Log() + prior + " --odometry-only -o " + odo + " --json"));
  // One TUM line per scan, stamped with the log's time stamps (10 Hz from 0).
  const auto stamps = Stamps(est);
  ASSERT_EQ(stamps.size(), 80u);
  for (std::size_t i = 0; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i], 0.1 * double(i), 1e-6);
  const auto matched = Json(RunFacet("eval trajectory --est " + est + " --ref " + Log() + " --json"));
  const auto odometry = Json(RunFacet("eval trajectory --est " + odo + " --ref " + Log() + " --json"));
  EXPECT_TRUE(matched["by_index"].get<bool>());
  EXPECT_LT(matched["ate_rmse_m"].get<double>(), odometry["ate_rmse_m"].get<double>());
  EXPECT_LT(matched["ate_rmse_m"].get<double>(), 0.1);
  EXPECT_EQ(matched["segments"].size(), 2u);  // 1 m and 10 m
  // map_server files: P5 PGM, YAML naming it, PNG.
  std::ifstream pgm(map, std::ios::binary);
  std::string magic;
  pgm >> magic;
  EXPECT_EQ(magic, "P5");
  std::ifstream yaml(dir_ / "map.yaml");
  std::stringstream y;
  y << yaml.rdbuf();
  EXPECT_NE(y.str().find("image: map.pgm"), std::string::npos) << y.str();
  EXPECT_NE(y.str().find("resolution: 0.05"), std::string::npos) << y.str();
  EXPECT_TRUE(std::filesystem::file_size(dir_ / "map.png") > 100);
}

TEST_F(ScanmatchCli, WithoutOdometryAndWithNoisyOdometry) {
  for (const char* mode : {"none", "noisy"}) {
    SCOPED_TRACE(mode);
    const std::string est = (dir_ / (std::string(mode) + ".txt")).string();
    Json(RunFacet("scanmatch " + Log() + " --odometry " + mode + " -o " + est + " --json"));
    const auto e = Json(RunFacet("eval trajectory --est " + est + " --ref " + Log() + " --json"));
    EXPECT_LT(e["ate_rmse_m"].get<double>(), 0.2);
  }
  // The noisy prior is seeded: the same seed gives the same trajectory.
  const std::string a = (dir_ / "a.txt").string(), b = (dir_ / "b.txt").string();
  Json(RunFacet("scanmatch " + Log() + " --odometry noisy --odometry-only --seed 7 --json -o " + a));
  Json(RunFacet("scanmatch " + Log() + " --odometry noisy --odometry-only --seed 7 --json -o " + b));
  std::ifstream fa(a), fb(b);
  std::stringstream sa, sb;
  sa << fa.rdbuf();
  sb << fb.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

/// FLASER lines of a 4 m × 4 m box seen from (x, 0): n readings, given time stamp.
std::string Flaser(const std::vector<std::string>& ranges, double x, double t) {
  std::ostringstream s;
  s << "FLASER " << ranges.size();
  for (const auto& r : ranges) s << " " << r;
  s << " " << x << " 0 0 " << x << " 0 0 " << t << " host " << t << "\n";
  return s.str();
}

std::vector<std::string> BoxRanges() {
  std::vector<std::string> r;
  for (int i = 0; i < 181; ++i) {
    const double a = -M_PI / 2 + i * M_PI / 180.0;
    const double c = std::abs(std::cos(a)), s = std::abs(std::sin(a));
    r.push_back(std::to_string(std::min(c > 1e-9 ? 2.0 / c : 99.0, s > 1e-9 ? 2.0 / s : 99.0)));
  }
  return r;
}

TEST(ScanmatchBadInput, NanRangesEmptyScansAndTimeGoingBackAreCounted) {
  const auto dir = ScratchDir();
  auto with_nan = BoxRanges();
  with_nan[10] = "nan";
  with_nan[11] = "-1";
  const std::string text = Flaser(BoxRanges(), 0.0, 1.0) + Flaser(with_nan, 0.1, 2.0) + Flaser({}, 0.2, 3.0) +
                           Flaser(BoxRanges(), 0.3, 2.5) + Flaser(BoxRanges(), 0.3, 4.0);
  std::ofstream(dir / "bad.log") << text;
  const auto j = Json(RunFacet("scanmatch " + (dir / "bad.log").string() + " -o " + (dir / "p.txt").string() + " --json"));
  EXPECT_EQ(j["scans"], 4);
  EXPECT_EQ(j["skipped_backwards"], 1);
  EXPECT_EQ(j["empty_scans"], 1);
  EXPECT_EQ(j["dropped_invalid"], 2);
  EXPECT_EQ(Stamps(dir / "p.txt"), (std::vector<double>{1.0, 2.0, 3.0, 4.0}));
  const CliRun human = RunFacet("scanmatch " + (dir / "bad.log").string() + " -o " + (dir / "p.txt").string());
  EXPECT_NE(human.out.find("time went backwards"), std::string::npos) << human.out;
}

/// 181 ranges of a laser at (x, y, θ) inside the square room [−2, 2]² plus a 0.6 m box whose
/// corner is at (0.8, 0.8) (so that the room is not symmetric).
std::vector<std::string> RoomRanges(double x, double y, double theta) {
  std::vector<std::string> r;
  for (int i = 0; i < 181; ++i) {
    const double a = theta - M_PI / 2 + i * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
    double t = 99.0;
    if (std::abs(c) > 1e-9) t = std::min(t, ((c > 0 ? 2.0 : -2.0) - x) / c);
    if (std::abs(s) > 1e-9) t = std::min(t, ((s > 0 ? 2.0 : -2.0) - y) / s);
    for (int k = 0; k < 4; ++k) {  // the box's sides x, y ∈ [0.8, 1.4]
      const double wall = k % 2 == 0 ? 0.8 : 1.4;
      const bool vertical = k < 2;
      const double d = vertical ? c : s;
      if (std::abs(d) < 1e-9) continue;
      const double u = (wall - (vertical ? x : y)) / d, other = vertical ? y + u * s : x + u * c;
      if (u > 0 && other >= 0.8 && other <= 1.4) t = std::min(t, u);
    }
    r.push_back(std::to_string(t));
  }
  return r;
}

// A laser turning on the spot at (−0.5, −0.3), its FLASER poses being the laser's own (CARMEN's
// convention) in a log that declares robot_frontlaser_offset −0.04. With --pose-is-laser the
// estimate follows those poses; by default the points are placed 4 cm behind each pose, so the
// estimated frame swings round the laser and its rotation-induced error shows in the ATE. The
// sub-cell field, whose bias from the true pose is ~2 mm (the cell-centre field's, ~2 cm in this
// small room, would hide the 4 cm lever arm's effect).
TEST(ScanmatchFrames, PoseIsLaserEstimatesTheLogsPoseFrame) {
  const auto dir = ScratchDir();
  std::ostringstream text;
  text << "PARAM robot_frontlaser_offset -0.04 host 0\n";
  for (int k = 0; k <= 12; ++k) {
    const double theta = 0.1 * k;
    const auto r = RoomRanges(-0.5, -0.3, theta);
    text << "FLASER 181";
    for (const auto& v : r) text << " " << v;
    text << " -0.5 -0.3 " << theta << " -0.5 -0.3 " << theta << " " << k << " host " << k << "\n";
  }
  std::ofstream(dir / "turn.log") << text.str();
  const std::string log = (dir / "turn.log").string();
  double ate[2] = {0, 0};
  for (int laser = 0; laser < 2; ++laser) {
    const std::string est = (dir / ("p" + std::to_string(laser) + ".txt")).string();
    const auto run = Json(RunFacet("scanmatch " + log + " --odometry none --no-loop-closure --sub-cell -o " + est + " --json" +
                                   (laser ? " --pose-is-laser" : "")));
    EXPECT_EQ(run["pose_is_laser"].get<bool>(), laser == 1);
    EXPECT_EQ(run["fallbacks"], 0);
    ate[laser] = Json(RunFacet("eval trajectory --est " + est + " --ref " + log + " --json"))["ate_rmse_m"].get<double>();
  }
  EXPECT_LT(ate[1], 0.01);          // measured 6.3 mm
  EXPECT_GT(ate[0], 2.0 * ate[1]);  // measured 19.8 mm
}

TEST(ScanmatchBadInput, GarbageAndUsageErrorsExitTwo) {
  const auto dir = ScratchDir();
  std::ofstream(dir / "garbage.log") << Flaser(BoxRanges(), 0.0, 1.0) << "FLASER 3 1.0 xx\n";
  const CliRun g = RunFacet("scanmatch " + (dir / "garbage.log").string() + " -o " + (dir / "p.txt").string());
  EXPECT_EQ(g.exit_code, 2);
  EXPECT_NE(g.err.find("garbage.log:2"), std::string::npos) << g.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "p.txt"));
  std::ofstream(dir / "empty.log") << "# nothing\n";
  EXPECT_EQ(RunFacet("scanmatch " + (dir / "empty.log").string() + " -o " + (dir / "p.txt").string()).exit_code, 2);
  EXPECT_EQ(RunFacet("scanmatch " + (dir / "garbage.log").string() + " --odometry bogus -o x.txt").exit_code, 2);
  EXPECT_EQ(RunFacet("scanmatch " + (dir / "missing.log").string() + " -o x.txt").exit_code, 2);
  std::ofstream(dir / "one.txt") << "0 0 0 0 0 0 0 1\n";
  std::ofstream(dir / "other.txt") << "5 0 0 0 0 0 0 1\n6 1 0 0 0 0 0 1\n";
  const CliRun e = RunFacet("eval trajectory --est " + (dir / "one.txt").string() + " --ref " +
                            (dir / "other.txt").string() + " --json");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.out.find("match a reference pose"), std::string::npos) << e.out;
}

}  // namespace
}  // namespace facet::testing
