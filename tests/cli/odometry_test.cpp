// `facet odometry` through the binary: a simulated SR-3000 walk through the room, chained
// frame-to-frame ICP (and --global) against the simulator's poses.txt; bad folders, pose files
// and options.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

std::size_t CountTumLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  double v[8];
  while (in >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6] >> v[7]) ++n;
  return n;
}

TEST(OdometryCli, ChainsTheSimulatedWalkWithinACentimetre) {
  const auto dir = ScratchDir();
  const auto frames = dir / "frames";
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene room --frames 6 --seed 1 -o " + frames.string()).exit_code, 0);
  const auto poses = dir / "odometry.txt";
  const CliRun run = RunFacet("odometry " + frames.string() + " -o " + poses.string() + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["frames"], 6);
  EXPECT_EQ(j["failed_pairs"], 0) << j.dump();
  EXPECT_EQ(j["pairs"].size(), 5u);
  EXPECT_LT(j["ate_rmse_m"].get<double>(), 0.01) << j.dump();
  EXPECT_LT(j["rotation_max_deg"].get<double>(), 0.2) << j.dump();
  EXPECT_EQ(CountTumLines(poses), 6u);

  // --global: frames 3 apart still overlap, so closures are found and the graph converges.
  const CliRun global = RunFacet("odometry " + frames.string() + " -o " + poses.string() + " --global --json");
  ASSERT_EQ(global.exit_code, 0) << global.err;
  const nlohmann::json g = nlohmann::json::parse(global.out);
  EXPECT_GE(g["global"]["loop_closures"].get<int>(), 1) << g.dump();
  EXPECT_EQ(g["global"]["status"], "converged") << g.dump();
  EXPECT_LT(g["ate_rmse_m"].get<double>(), 0.01) << g.dump();
  EXPECT_EQ(CountTumLines(poses), 6u);

  // --search voxel-planes: the target's cell planes instead of the kd-tree; every pair converges and
  // the chain stays within the voxel-plane pair test's 2 cm (tests/registration/voxel_planes_test.cpp).
  const CliRun voxel = RunFacet("odometry " + frames.string() + " -o " + poses.string() + " --search voxel-planes --json");
  ASSERT_EQ(voxel.exit_code, 0) << voxel.err;
  const nlohmann::json v = nlohmann::json::parse(voxel.out);
  EXPECT_EQ(v["failed_pairs"], 0) << v.dump();
  EXPECT_LT(v["ate_rmse_m"].get<double>(), 0.02) << v.dump();

  // --search projective (each target frame's image): every pair converges, the chain within the
  // default's 1 cm.
  const CliRun proj = RunFacet("odometry " + frames.string() + " -o " + poses.string() + " --search projective --json");
  ASSERT_EQ(proj.exit_code, 0) << proj.err;
  const nlohmann::json pj = nlohmann::json::parse(proj.out);
  EXPECT_EQ(pj["failed_pairs"], 0) << pj.dump();
  EXPECT_LT(pj["ate_rmse_m"].get<double>(), 0.01) << pj.dump();

  // --method gicp (generalized ICP): every pair converges, the chain within the default's bounds.
  const CliRun gicp = RunFacet("odometry " + frames.string() + " -o " + poses.string() + " --method gicp --json");
  ASSERT_EQ(gicp.exit_code, 0) << gicp.err;
  const nlohmann::json gj = nlohmann::json::parse(gicp.out);
  EXPECT_EQ(gj["failed_pairs"], 0) << gj.dump();
  EXPECT_LT(gj["ate_rmse_m"].get<double>(), 0.01) << gj.dump();
  EXPECT_LT(gj["rotation_max_deg"].get<double>(), 0.2) << gj.dump();
  EXPECT_EQ(CountTumLines(poses), 6u);
}

TEST(OdometryCli, BadInputIsAUsageError) {
  const auto dir = ScratchDir();
  const auto out = (dir / "out.txt").string();
  EXPECT_EQ(RunFacet("odometry " + (dir / "missing").string() + " -o " + out).exit_code, 2);
  // One frame is not a sequence.
  const auto one = dir / "one";
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene room --frames 1 -o " + one.string()).exit_code, 0);
  const CliRun single = RunFacet("odometry " + one.string() + " -o " + out);
  EXPECT_EQ(single.exit_code, 2);
  EXPECT_NE(single.err.find("needs 2 or more"), std::string::npos) << single.err;
  // A broken poses.txt names its line.
  const auto two = dir / "two";
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene room --frames 2 -o " + two.string()).exit_code, 0);
  std::ofstream(two / "poses.txt") << "0 1 2 1.2 0.5 -0.5 0.5 -0.5\n1 1.1 2 oops\n";
  const CliRun broken = RunFacet("odometry " + two.string() + " -o " + out);
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.err.find("poses.txt:2"), std::string::npos) << broken.err;
  std::ofstream(two / "poses.txt") << "0 1 2 1.2 0.5 -0.5 0.5 -0.5\n";
  EXPECT_EQ(RunFacet("odometry " + two.string() + " -o " + out).exit_code, 2);  // 1 pose for 2 frames
  std::filesystem::remove(two / "poses.txt");
  EXPECT_EQ(RunFacet("odometry " + two.string() + " -o " + out + " --method nope").exit_code, 2);
  EXPECT_EQ(RunFacet("odometry " + two.string() + " -o " + out + " --search nope").exit_code, 2);
  EXPECT_EQ(RunFacet("odometry " + two.string() + " -o " + out).exit_code, 0);
  EXPECT_EQ(CountTumLines(out), 2u);
}

}  // namespace
}  // namespace facet::testing
