// facet run's pipeline on simulated frames and sequences: the stages' outputs, failures that keep
// the earlier outputs, and the numbers against the simulator's ground truth.
#include "facet/pipeline/run.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"
#include "facet/io/trajectory.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "support/test_data.hpp"

namespace facet::pipeline {
namespace {

// Frames of the simulated SR-3000 in the room (each with plane_id ground truth) and poses.txt.
std::filesystem::path SimulateRoom(const std::filesystem::path& dir, std::size_t frames) {
  std::filesystem::create_directories(dir);
  const sensor::RoomConfig room;
  const sensor::RayCaster caster(sensor::MakeRoom(room));
  std::vector<io::StampedPose> poses;
  const std::vector<Pose3> path = sensor::RoomPath(room, frames);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Pose3 T = sensor::CameraPose(path[i]);
    io::WritePcd(dir / ("frame_" + std::to_string(i) + ".pcd"),
                 sensor::SimulateRangeCamera(caster, sensor::Sr3000Camera(), T, sensor::FrameSeed(7, i)));
    poses.push_back({0.04 * static_cast<double>(i), T});
  }
  io::WriteTumTrajectory(dir / "poses.txt", poses);
  return dir;
}

nlohmann::json ReadJson(const std::filesystem::path& p) { return nlohmann::json::parse(io::ReadWholeFile(p)); }

TEST(RunPipeline, SingleFrameRunsEveryStageAndWritesTheirFiles) {
  const auto scratch = facet::testing::ScratchDir();
  const auto data = SimulateRoom(scratch / "data", 1);
  const auto out = scratch / "out";
  const RunResult r = RunPipeline(data / "frame_0.pcd", RunConfig{}, out);
  ASSERT_TRUE(r.ok()) << r.ToJson().dump(2);
  std::vector<std::string> names;
  for (const StageReport& s : r.stages) {
    names.push_back(s.name);
    EXPECT_EQ(s.status, StageStatus::kOk) << s.name << ": " << s.message;
    EXPECT_TRUE(std::filesystem::exists(out / (s.name + ".summary.json"))) << s.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"input", "planes", "evaluation", "polygons", "labels", "refinement",
                                             "report"}));
  for (const char* f : {"planes.json", "labels.pcd", "planes.png", "model.ply", "polygons.json", "model.png",
                        "semantic.json", "refined_planes.json", "report.html", "run.json"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  // The room's large planes are found and detected correctly against the simulator's plane_id.
  const StageReport* eval = r.Find("evaluation");
  ASSERT_NE(eval, nullptr);
  EXPECT_GE(eval->summary["correct"].get<int>(), 5) << eval->summary.dump();
  EXPECT_EQ(eval->summary["under_segmented"].get<int>(), 0);
  const StageReport* polygons = r.Find("polygons");
  EXPECT_GT(polygons->summary["compression_rate"].get<double>(), 0.95);
  EXPECT_LT(polygons->summary["rms_error_m"].get<double>(), 0.02);
  // The room seen by the camera: its floor, ceiling and walls get their labels (up = −y), and the
  // refinement makes the parallel and orthogonal pairs exact.
  const nlohmann::json labels = r.Find("labels")->summary["labels"];
  EXPECT_EQ(labels.value("floor", 0), 1) << labels.dump();
  EXPECT_EQ(labels.value("ceiling", 0), 1) << labels.dump();
  EXPECT_GE(labels.value("wall", 0), 2) << labels.dump();
  const nlohmann::json refined = r.Find("refinement")->summary;
  EXPECT_LT(refined["max_violation_after_deg"].get<double>(), 0.1) << refined.dump();
  EXPECT_LE(refined["energy_after"].get<double>(), refined["energy_before"].get<double>());
  // run.json is the result, and planes.json carries the same planes as the stage.
  EXPECT_EQ(ReadJson(out / "run.json"), r.ToJson());
  EXPECT_EQ(ReadJson(out / "planes.json")["planes"].size(), r.Find("planes")->summary["plane_count"].get<std::size_t>());
}

TEST(RunPipeline, TheReportCarriesTheCountsTheViewerAndNoExternalResource) {
  const auto scratch = facet::testing::ScratchDir();
  const auto data = SimulateRoom(scratch / "data", 1);
  const RunResult r = RunPipeline(data / "frame_0.pcd", RunConfig{}, scratch / "out");
  const std::string html = io::ReadWholeFile(scratch / "out" / "report.html");
  const std::string planes = r.Find("planes")->summary["plane_count"].dump();
  EXPECT_NE(html.find("id=\"count-planes\">" + planes + "<"), std::string::npos);
  EXPECT_NE(html.find("id=\"facet-scene\""), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  // Self-contained: nothing is fetched from a network.
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("import("), std::string::npos);
}

TEST(RunPipeline, AFailedStageKeepsTheEarlierOutputsAndSkipsItsDependants) {
  const auto scratch = facet::testing::ScratchDir();
  const auto bad = scratch / "broken.pcd";
  io::WriteFileAtomically(bad, "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                               "WIDTH 5\nHEIGHT 1\nPOINTS 5\nDATA ascii\n1 2 3\n");
  const RunResult r = RunPipeline(bad, RunConfig{}, scratch / "out");
  EXPECT_FALSE(r.ok());
  ASSERT_NE(r.Find("input"), nullptr);
  EXPECT_EQ(r.Find("input")->status, StageStatus::kFailed);
  EXPECT_NE(r.Find("input")->message.find("broken.pcd"), std::string::npos) << r.Find("input")->message;
  EXPECT_EQ(r.Find("planes")->status, StageStatus::kSkipped);
  EXPECT_EQ(r.Find("polygons")->status, StageStatus::kSkipped);
  // The report still says what happened.
  EXPECT_EQ(r.Find("report")->status, StageStatus::kOk);
  const std::string html = io::ReadWholeFile(scratch / "out" / "report.html");
  EXPECT_NE(html.find("data-stage=\"input\" data-status=\"failed\""), std::string::npos);
  EXPECT_FALSE(ReadJson(scratch / "out" / "run.json")["ok"].get<bool>());
}

TEST(RunPipeline, ALaterFailureLeavesTheEarlierStagesFiles) {
  const auto scratch = facet::testing::ScratchDir();
  const auto data = SimulateRoom(scratch / "data", 1);
  const auto out = scratch / "out";
  // polygons.json cannot be written: a folder of that name stands in the way.
  std::filesystem::create_directories(out / "polygons.json" / "x");
  const RunResult r = RunPipeline(data / "frame_0.pcd", RunConfig{}, out);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.Find("planes")->status, StageStatus::kOk);
  EXPECT_EQ(r.Find("polygons")->status, StageStatus::kFailed);
  EXPECT_TRUE(std::filesystem::exists(out / "planes.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "labels.pcd"));
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
}

TEST(RunPipeline, TheConfigChoosesTheStagesAndMethods) {
  const auto scratch = facet::testing::ScratchDir();
  const auto data = SimulateRoom(scratch / "data", 1);
  RunConfig c;
  c.polygons.enabled = false;
  c.planes.method = PlaneMethod::kRansacIcp;
  const RunResult r = RunPipeline(data / "frame_0.pcd", c, scratch / "out");
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.Find("polygons"), nullptr);
  EXPECT_EQ(r.Find("planes")->summary["method"], "ransac-icp");
  EXPECT_FALSE(std::filesystem::exists(scratch / "out" / "model.ply"));
}

TEST(RunPipeline, ASequenceIsRegisteredMergedAndModelled) {
  const auto scratch = facet::testing::ScratchDir();
  const auto data = SimulateRoom(scratch / "seq", 3);
  const auto out = scratch / "out";
  const RunResult r = RunPipeline(data, RunConfig{}, out);
  ASSERT_NE(r.Find("registration"), nullptr);
  EXPECT_EQ(r.Find("registration")->status, StageStatus::kOk);
  EXPECT_EQ(r.Find("map")->status, StageStatus::kOk);
  EXPECT_EQ(r.Find("input")->summary["frames"].get<int>(), 3);
  const auto trajectory = io::ReadTumTrajectory(out / "trajectory.txt");
  ASSERT_EQ(trajectory.size(), 3u);
  EXPECT_TRUE(trajectory.front().pose.translation.isZero());
  EXPECT_TRUE(r.Find("registration")->summary.contains("ate_rmse_m"));  // compared with poses.txt
  const std::size_t map_points = r.Find("map")->summary["map_points"].get<std::size_t>();
  EXPECT_GT(map_points, 10000u);
  EXPECT_LT(map_points, r.Find("map")->summary["input_points"].get<std::size_t>());
  EXPECT_GE(r.Find("planes")->summary["plane_count"].get<int>(), 4);
  EXPECT_TRUE(std::filesystem::exists(out / "map.pcd"));
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
}

TEST(RunPipeline, BadPathsAreErrorsNotCrashes) {
  const auto scratch = facet::testing::ScratchDir();
  EXPECT_THROW(RunPipeline(scratch / "absent.pcd", RunConfig{}, scratch / "out"), IoError);
  std::filesystem::create_directories(scratch / "empty");
  const RunResult r = RunPipeline(scratch / "empty", RunConfig{}, scratch / "out2");
  EXPECT_EQ(r.Find("input")->status, StageStatus::kFailed);
  EXPECT_NE(r.Find("input")->message.find("at least 2 frames"), std::string::npos);
  RunConfig c;
  c.report.max_viewer_points = 3;
  EXPECT_THROW(RunPipeline(scratch / "empty", c, scratch / "out3"), std::invalid_argument);
}

}  // namespace
}  // namespace facet::pipeline

namespace facet::pipeline {
namespace {

TEST(RunPipeline, AMissingClassifierModelFailsOnlyThatStage) {
  const auto scratch = facet::testing::ScratchDir();
  const auto data = SimulateRoom(scratch / "data", 1);
  RunConfig c;
  c.classification.enabled = true;
  c.classification.model = (scratch / "absent.model").string();
  const RunResult r = RunPipeline(data / "frame_0.pcd", c, scratch / "out");
  EXPECT_FALSE(r.ok());
  ASSERT_NE(r.Find("classification"), nullptr);
  EXPECT_EQ(r.Find("classification")->status, StageStatus::kFailed);
  EXPECT_NE(r.Find("classification")->message.find("absent.model"), std::string::npos) << r.Find("classification")->message;
  EXPECT_EQ(r.Find("planes")->status, StageStatus::kOk);  // does not need the classes
  EXPECT_EQ(r.Find("polygons")->status, StageStatus::kOk);
  c.classification.model.clear();
  EXPECT_THROW(RunPipeline(data / "frame_0.pcd", c, scratch / "out2"), std::invalid_argument);
}

}  // namespace
}  // namespace facet::pipeline

namespace facet::pipeline {
namespace {

TEST(RunPipeline, TheFilterStageRunsBeforeThePlanesWhenEnabled) {
  const auto scratch = facet::testing::ScratchDir();
  const auto data = SimulateRoom(scratch / "data", 1);
  RunConfig c;
  c.filter.enabled = true;
  const RunResult r = RunPipeline(data / "frame_0.pcd", c, scratch / "out");
  ASSERT_TRUE(r.ok()) << r.ToJson().dump(2);
  ASSERT_NE(r.Find("filter"), nullptr);
  const nlohmann::json& f = r.Find("filter")->summary;
  EXPECT_LT(f["output_valid"].get<std::size_t>(), f["input_valid"].get<std::size_t>());  // mixed pixels, outliers
  EXPECT_GT(f["output_valid"].get<std::size_t>(), f["input_valid"].get<std::size_t>() * 8 / 10);
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "filtered.pcd"));
  // The planes are still found on the filtered frame.
  EXPECT_GE(r.Find("evaluation")->summary["correct"].get<int>(), 5);
  EXPECT_EQ(RunPipeline(data / "frame_0.pcd", RunConfig{}, scratch / "out2").Find("filter"), nullptr);  // off by default
}

}  // namespace
}  // namespace facet::pipeline
