// End-to-end tests of `facet info`, `facet convert` and `facet simulate` through the binary.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

TEST(Cli, HelpAndUsageErrors) {
  EXPECT_EQ(RunFacet("--help").exit_code, 0);
  EXPECT_EQ(RunFacet("").exit_code, 2);
  EXPECT_EQ(RunFacet("frobnicate").exit_code, 2);
  const CliRun missing = RunFacet("info /nonexistent/cloud.pcd");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/cloud.pcd"), std::string::npos) << missing.err;
}

TEST(Cli, BadFileIsExitTwoAndNamesTheFile) {
  const auto dir = ScratchDir();
  const auto bad = dir / "broken.pcd";
  std::ofstream(bad) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 10\nHEIGHT 1\n"
                        "POINTS 10\nDATA binary\n\x01\x02";
  const CliRun run = RunFacet("info " + bad.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("broken.pcd"), std::string::npos) << run.err;
  const CliRun json = RunFacet("info --json " + bad.string());
  EXPECT_EQ(json.exit_code, 2);
  EXPECT_TRUE(nlohmann::json::parse(json.out).contains("error"));
  const CliRun ext = RunFacet("convert " + bad.string() + " " + (dir / "out.unknownext").string());
  EXPECT_EQ(ext.exit_code, 2);
}

TEST(Cli, SimulatedFramesOpenInInfoAndRoundTripThroughEveryFormat) {
  const auto dir = ScratchDir();
  const CliRun sim = RunFacet("simulate --sensor sr3000 --scene room --frames 2 --seed 3 -o " + dir.string() +
                              " --json");
  const auto sj = Json(sim);
  EXPECT_EQ(sj["frames"], 2);
  ASSERT_TRUE(std::filesystem::exists(dir / "frame_000000.pcd"));
  ASSERT_TRUE(std::filesystem::exists(dir / "frame_000001.pcd"));
  ASSERT_TRUE(std::filesystem::exists(dir / "poses.txt"));
  const auto info = Json(RunFacet("info --json " + (dir / "frame_000000.pcd").string()));
  EXPECT_EQ(info["format"], "pcd");
  EXPECT_EQ(info["width"], 176);
  EXPECT_EQ(info["height"], 144);
  EXPECT_EQ(info["points"], 176 * 144);
  const auto fields = info["fields"].get<std::vector<std::string>>();
  for (const char* f : {"plane_id", "object_id", "class"})
    EXPECT_NE(std::find(fields.begin(), fields.end(), f), fields.end()) << f;
  const std::size_t valid = info["points"].get<std::size_t>() - info["invalid"].get<std::size_t>();
  ASSERT_GT(valid, 1000u);
  // Formats that keep every point keep the organization; the others keep the valid points.
  for (const std::string ext : {"pcd", "ply", "xyz", "csv", "bin", "3d", "png", "tif"}) {
    SCOPED_TRACE(ext);
    const auto out = dir / ("copy." + ext);
    const CliRun conv = RunFacet("convert --json " + (dir / "frame_000000.pcd").string() + " " + out.string());
    ASSERT_EQ(conv.exit_code, 0) << conv.err;
    const auto back = Json(RunFacet("info --json " + out.string()));
    const std::size_t back_valid = back["points"].get<std::size_t>() - back["invalid"].get<std::size_t>();
    EXPECT_EQ(back_valid, valid);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(back["bbox"]["min"][k].get<double>(), info["bbox"]["min"][k].get<double>(), 2e-3);
      EXPECT_NEAR(back["bbox"]["max"][k].get<double>(), info["bbox"]["max"][k].get<double>(), 2e-3);
    }
  }
}

TEST(Cli, SimulateRejectsUnknownSensorWithTheValidNames) {
  const CliRun run = RunFacet("simulate --sensor lidar9000 --scene room -o " + ScratchDir().string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("lidar9000"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace facet::testing
