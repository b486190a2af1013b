// `facet run` and `facet demo` through the binary: outputs, exit codes, --json, the config file.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

TEST(RunCli, RunsAFrameAndPrintsRunJson) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene three-walls -o " + (dir / "data").string()).exit_code, 0);
  const CliRun run = RunFacet("run " + (dir / "data" / "frame_000000.pcd").string() + " -o " + (dir / "out").string() + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  std::vector<std::string> names;
  for (const auto& st : j["stages"]) names.push_back(st["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"input", "planes", "evaluation", "polygons", "labels", "refinement",
                                             "report"}));
  EXPECT_EQ(j["stages"][1]["name"], "planes");
  EXPECT_GE(j["stages"][1]["summary"]["plane_count"].get<int>(), 3);  // the three walls
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "report.html"));
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "out" / "run.json")), j);
}

TEST(RunCli, TheConfigFileIsReadAndItsErrorsNameTheKey) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene three-walls -o " + (dir / "data").string()).exit_code, 0);
  const std::string frame = (dir / "data" / "frame_000000.pcd").string();
  std::ofstream(dir / "good.json") << R"({"planes": {"method": "ransac-icp"}, "polygons": {"enabled": false}})";
  const CliRun good = RunFacet("run " + frame + " --config " + (dir / "good.json").string() + " -o " +
                               (dir / "out").string() + " --json --quiet");
  ASSERT_EQ(good.exit_code, 0) << good.err;
  const nlohmann::json j = nlohmann::json::parse(good.out);
  EXPECT_EQ(j["stages"][1]["summary"]["method"], "ransac-icp");
  for (const auto& st : j["stages"]) EXPECT_NE(st["name"], "polygons");  // switched off
  std::ofstream(dir / "bad.json") << R"({"planes": {"thresholds": {"gama_m": 0.1}}})";
  const CliRun bad = RunFacet("run " + frame + " --config " + (dir / "bad.json").string() + " -o " + (dir / "o2").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.json:planes.thresholds.gama_m: unknown key"), std::string::npos) << bad.err;
  // --print-config is a complete config: read back, it changes nothing.
  const CliRun print = RunFacet("run --print-config");
  ASSERT_EQ(print.exit_code, 0);
  std::ofstream(dir / "defaults.json") << print.out;
  EXPECT_EQ(RunFacet("run " + frame + " --config " + (dir / "defaults.json").string() + " -o " + (dir / "o3").string() +
                     " --quiet")
                .exit_code,
            0);
}

TEST(RunCli, AFailedStageExitsWithOneAndKeepsTheReport) {
  const auto dir = ScratchDir();
  std::ofstream(dir / "empty.xyz") << "# nothing\n";
  const CliRun run = RunFacet("run " + (dir / "empty.xyz").string() + " -o " + (dir / "out").string() + " --json");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "report.html"));
  EXPECT_EQ(RunFacet("run " + (dir / "absent.pcd").string() + " -o " + (dir / "o").string()).exit_code, 2);
  EXPECT_EQ(RunFacet("run " + (dir / "empty.xyz").string()).exit_code, 2);  // no -o
}

TEST(DemoCli, WritesTheReportsAndTheIndex) {
  const auto dir = ScratchDir();
  const CliRun run = RunFacet("demo -o " + (dir / "demo").string() + " --shared " + (dir / "none").string() + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  ASSERT_EQ(j["runs"].size(), 2u);  // no shared data here: the two simulated runs
  for (const auto& r : j["runs"]) {
    EXPECT_TRUE(std::filesystem::exists(r["report"].get<std::string>())) << r.dump();
    EXPECT_GE(r["planes"].get<int>(), 5) << r.dump();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "demo" / "index.html"));
}

}  // namespace
}  // namespace facet::testing

namespace facet::testing {
namespace {

TEST(RunCli, TheFieldStageRunsSeed004OnAFieldRowsSequence) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunFacet("simulate --sensor camcube --scene field-rows --frames 4 -o " + (dir / "rows").string()).exit_code, 0);
  std::ofstream(dir / "field.json") << R"({"field": {"enabled": true}, "labels": {"enabled": false}})";
  const CliRun run = RunFacet("run " + (dir / "rows").string() + " --config " + (dir / "field.json").string() + " -o " +
                              (dir / "out").string() + " --json --quiet");
  ASSERT_NE(run.out, "") << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const nlohmann::json* field = nullptr;
  for (const auto& s : j["stages"])
    if (s["name"] == "field") field = &s;
  ASSERT_NE(field, nullptr) << j.dump();
  EXPECT_EQ((*field)["status"], "ok") << (*field)["message"];
  const nlohmann::json& f = (*field)["summary"];
  EXPECT_EQ(f["frames"].get<int>(), 4);
  const auto& d = f["decisions"];
  EXPECT_EQ(d["left"].get<int>() + d["right"].get<int>() + d["straight"].get<int>() + d["stop"].get<int>(), 4);
  EXPECT_GT(f["canopy_volume_m3"].get<double>(), 0.0);
  EXPECT_TRUE(f.contains("canopy_volume_truth_m3"));  // the simulator's ground truth is compared
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "field" / "decisions.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "field" / "height.png"));
}

}  // namespace
}  // namespace facet::testing
