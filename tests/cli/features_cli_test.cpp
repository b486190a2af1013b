// `facet register --method features` and `facet odometry --method features` through the binary on
// real SR4000 frames (sr4000-tof-frames; skipped without ../shared): frames of one static camera
// position register to about the identity; a folder of them chains to poses near the first.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

TEST(FeaturesCli, RegistersStaticSr4000FramesToTheIdentity) {
  FACET_REQUIRE_SHARED(data, "sr4000-tof-frames/VRO/Translation/Y1");
  const std::string source = (data / "frm_0002.dat").string(), target = (data / "frm_0001.dat").string();
  // Features alone reach centimetres on this sensor (2.2 cm here; docs/registration.md), with the
  // ICP refinement millimetres.
  for (const bool refine : {false, true}) {
    SCOPED_TRACE(refine ? "--refine" : "features only");
    const CliRun run =
        RunFacet("register " + source + " " + target + " --method features --json" + (refine ? " --refine" : ""));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json j = nlohmann::json::parse(run.out);
    for (const char* key : {"translation", "quaternion", "converged", "rmse", "inliers", "time_ms", "status"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j["converged"].get<bool>()) << j.dump();
    EXPECT_EQ(j["refined"].get<bool>(), refine) << j.dump();
    const auto t = j["translation"];
    EXPECT_LT(std::hypot(t[0].get<double>(), t[1].get<double>(), t[2].get<double>()), refine ? 0.005 : 0.05)
        << j.dump();
    EXPECT_GT(std::abs(j["quaternion"][3].get<double>()), std::cos((refine ? 0.15 : 1.0) * M_PI / 360.0));
  }
  EXPECT_EQ(RunFacet("register " + source + " " + target + " --method features --detector surf").exit_code, 2);
}

TEST(FeaturesCli, OdometryOverAStaticPosition) {
  FACET_REQUIRE_SHARED(data, "sr4000-tof-frames/VRO/Translation/Y2");
  const auto dir = ScratchDir();
  const auto frames = dir / "frames";
  std::filesystem::create_directories(frames);
  for (const char* f : {"frm_0001.dat", "frm_0002.dat", "frm_0003.dat", "frm_0004.dat"})
    std::filesystem::create_symlink(data / f, frames / f);  // links, not copies of the data
  const auto poses = dir / "poses.txt";
  const CliRun run = RunFacet("odometry " + frames.string() + " -o " + poses.string() + " --method features --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["frames"], 4);
  EXPECT_EQ(j["failed_pairs"], 0) << j.dump();
  double last_sigma = 0.0;
  for (const auto& p : j["pairs"]) {
    EXPECT_EQ(p["status"], "converged") << p.dump();
    const double sigma = p["chained_sigma_translation_m"].get<double>();
    EXPECT_GT(sigma, last_sigma) << "the chained covariance grows";
    last_sigma = sigma;
  }
  // An unorganized cloud has no amplitude image: reported as such, not a crash or a pose.
  const auto xyz = dir / "points.xyz";
  std::ofstream(xyz) << "0 0 1\n0 1 1\n1 0 1\n1 1 2\n0.5 0.5 1\n0.2 0.7 1.5\n";
  const CliRun bad =
      RunFacet("register " + (data / "frm_0001.dat").string() + " " + xyz.string() + " --method features --json");
  ASSERT_EQ(bad.exit_code, 0) << bad.err;
  const nlohmann::json b = nlohmann::json::parse(bad.out);
  EXPECT_FALSE(b["converged"].get<bool>());
  EXPECT_EQ(b["status"], "not_organized") << b.dump();
}

}  // namespace
}  // namespace facet::testing
