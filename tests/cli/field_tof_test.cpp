// `facet field` and `facet tof decode` through the binary, on simulated CamCube frames.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/depth_image.hpp"
#include "facet/io/pcd.hpp"
#include "facet/sensor/scenes.hpp"
#include "facet/sensor/simulate.hpp"
#include "facet/sensor/tof.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

std::size_t Lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(FieldCli, RunsTheSequenceAndReportsTruthAndBadInput) {
  const auto sim = ScratchDir() / "sim", out = ScratchDir() / "out";
  ASSERT_EQ(RunFacet("simulate --sensor camcube --scene field-rows --frames 8 -o " + sim.string()).exit_code,
            0);
  const CliRun run = RunFacet("field " + sim.string() + " --voxel 0.05 -o " + out.string() + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  for (const char* key : {"frames", "canopy_volume_m3", "decisions", "time_ms_per_frame",
                          "canopy_volume_truth_m3", "decision_accuracy"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["frames"].get<int>(), 8);
  int sum = 0;
  for (const char* d : {"left", "right", "straight", "stop"}) sum += j["decisions"][d].get<int>();
  EXPECT_EQ(sum, 8);
  EXPECT_GT(j["canopy_volume_m3"].get<double>(), 0.0);
  EXPECT_GE(j["decision_accuracy"].get<double>(), 0.0);
  EXPECT_EQ(Lines(out / "decisions.csv"), 9u);
  for (const char* f : {"height.png", "density.png", "columns.csv"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;

  // A NaN pose is reported for its frame (stop), not a crash; a malformed line is bad input.
  std::ifstream in(sim / "poses.txt");
  std::string first, rest, line;
  std::getline(in, first);
  while (std::getline(in, line)) rest += line + "\n";
  std::string poses = "0 nan 0 0 0 0 0 1\n";
  poses += rest;
  io::WriteFileAtomically(sim / "poses.txt", poses);
  const CliRun nan_run = RunFacet("field " + sim.string() + " -o " + out.string() + " --json");
  ASSERT_EQ(nan_run.exit_code, 0) << nan_run.err;
  std::ifstream csv(out / "decisions.csv");
  std::getline(csv, line);
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("0,bad_pose,stop,", 0), 0u) << line;
  poses = "0 1 2 x 0 0 0 1\n";
  poses += rest;
  io::WriteFileAtomically(sim / "poses.txt", poses);
  const CliRun bad = RunFacet("field " + sim.string() + " -o " + out.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("poses.txt:1"), std::string::npos) << bad.err;
  io::WriteFileAtomically(sim / "poses.txt", rest);  // one pose short
  EXPECT_EQ(RunFacet("field " + sim.string() + " -o " + out.string()).exit_code, 2);
  EXPECT_EQ(RunFacet("field " + sim.string() + " --voxel 0 -o " + out.string()).exit_code, 2);
  EXPECT_EQ(RunFacet("field /nonexistent -o " + out.string()).exit_code, 2);
  EXPECT_EQ(RunFacet("field " + out.string() + " -o " + out.string()).exit_code, 2);  // no frames
}

// Line `n` (0 = the header) of a CSV file.
std::string CsvLine(const std::filesystem::path& path, std::size_t n) {
  std::ifstream in(path);
  std::string line;
  for (std::size_t i = 0; i <= n && std::getline(in, line); ++i) {
  }
  return line;
}

TEST(FieldCli, RunsRawPhaseFramesOfTheCamCubeAndTheSr3000) {
  const auto dir = ScratchDir();  // (each call empties it)
  const auto sim = dir / "raw", out = dir / "out";
  const CliRun simulated =
      RunFacet("simulate --sensor camcube --scene field-rows --frames 4 --raw -o " + sim.string() + " --json");
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(simulated.out)["modulation_frequency_hz"].get<double>(), 20e6);
  for (int k = 1; k <= 4; ++k)
    EXPECT_TRUE(std::filesystem::exists(sim / ("frame_000003_m" + std::to_string(k) + ".png"))) << k;
  const CliRun raw = RunFacet("field " + sim.string() + " -o " + out.string() + " --json");
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  const nlohmann::json jr = nlohmann::json::parse(raw.out);
  EXPECT_EQ(jr["input"], "raw");
  EXPECT_EQ(jr["frames"].get<int>(), 4);
  EXPECT_TRUE(jr.contains("decision_accuracy"));  // the truth comes from the PCDs beside the images
  const CliRun pcd = RunFacet("field " + sim.string() + " --input pcd -o " + out.string() + " --json");
  ASSERT_EQ(pcd.exit_code, 0) << pcd.err;
  const nlohmann::json jp = nlohmann::json::parse(pcd.out);
  EXPECT_EQ(jp["input"], "pcd");
  // Decoding the 16-bit phases (rounding, saturation) changes the map little.
  ASSERT_GT(jp["canopy_volume_m3"].get<double>(), 0.0);
  EXPECT_NEAR(jr["canopy_volume_m3"].get<double>() / jp["canopy_volume_m3"].get<double>(), 1.0, 0.1);

  // Poses from ICP: reported with their error against poses.txt.
  const CliRun icp = RunFacet("field " + sim.string() + " --poses icp -o " + out.string() + " --json");
  ASSERT_EQ(icp.exit_code, 0) << icp.err;
  const nlohmann::json ji = nlohmann::json::parse(icp.out);
  EXPECT_EQ(ji["poses"], "icp");
  EXPECT_EQ(ji["icp"]["pairs"].get<int>(), 3);
  EXPECT_LT(ji["pose_error_m"]["max"].get<double>(), 0.1);

  // The SR-3000 (176×144) through the same path.
  const auto sr = dir / "raw_sr3000";
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene field-rows --frames 2 --raw -o " + sr.string()).exit_code, 0);
  const CliRun sr_run = RunFacet("field " + sr.string() + " -o " + out.string() + " --json");
  ASSERT_EQ(sr_run.exit_code, 0) << sr_run.err;
  EXPECT_EQ(nlohmann::json::parse(sr_run.out)["input"], "raw");

  // Bad input: a phase image of another size stops that frame; a missing one names the file.
  io::WriteFileAtomically(sim / "frame_000002_m2.png", io::EncodePng16({2, 2, {1, 2, 3, 4}}));
  const CliRun mismatched = RunFacet("field " + sim.string() + " -o " + out.string() + " --json");
  ASSERT_EQ(mismatched.exit_code, 0) << mismatched.err;
  EXPECT_EQ(CsvLine(out / "decisions.csv", 3).rfind("2,decode_failed,stop,", 0), 0u);
  std::filesystem::remove(sim / "frame_000003_m3.png");
  const CliRun missing = RunFacet("field " + sim.string() + " -o " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("frame_000003_m3.png"), std::string::npos) << missing.err;
  EXPECT_EQ(RunFacet("field " + sim.string() + " --poses gps -o " + out.string()).exit_code, 2);
  EXPECT_EQ(RunFacet("field " + out.string() + " --input raw -o " + out.string()).exit_code, 2);
  EXPECT_EQ(RunFacet("simulate --sensor kinect --scene room --raw -o " + sr.string()).exit_code, 2);
}

// Four 16-bit PNG phase images of a simulated CamCube frame at `frequency_hz`.
std::vector<std::string> WritePhases(const PointCloud& frame, double frequency_hz,
                                     const std::filesystem::path& dir) {
  sensor::TofRawConfig config;
  config.modulation_frequency_hz = frequency_hz;
  const sensor::TofPhaseImages raw = sensor::SimulateTofRaw(frame, config, 1);
  std::vector<std::string> files;
  for (int k = 0; k < 4; ++k) {
    io::Raster16 r{raw.width, raw.height, {}};
    for (float m : raw.m[k]) r.pixels.push_back(static_cast<std::uint16_t>(m));
    std::string name = "m";
    name += std::to_string(k + 1);
    name += "_";
    name += std::to_string(static_cast<int>(frequency_hz));
    name += ".png";
    files.push_back((dir / name).string());
    io::WriteFileAtomically(files.back(), io::EncodePng16(r));
  }
  return files;
}

TEST(TofCli, DecodesPhaseImagesToTheSimulatedRanges) {
  const auto dir = ScratchDir();
  const sensor::FieldRowsConfig scene;
  const sensor::RayCaster caster(sensor::MakeFieldRows(scene));
  const PointCloud frame = sensor::SimulateRangeCamera(
      caster, sensor::CamCube2Camera(), sensor::CameraPose(sensor::FieldRowsPath(scene, 1)[0]), 1);
  const auto f20 = WritePhases(frame, 20e6, dir), f16 = WritePhases(frame, 16e6, dir);
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + " ";
    return s;
  };
  const auto pcd = dir / "frame.pcd";
  const CliRun run = RunFacet("tof decode " + join(f20) + "--frequency 20e6 -o " + pcd.string() + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_NEAR(j["ambiguity_m"].get<double>(), 7.4948, 1e-3);
  EXPECT_EQ(j["width"].get<int>(), 204);
  const PointCloud decoded = io::ReadPcd(pcd);
  ASSERT_EQ(decoded.size(), frame.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (!frame.IsValid(i) || !decoded.IsValid(i)) continue;
    ++compared;
    // Rounding the samples to counts moves the phase by up to ~1/A rad (A: amplitude in counts).
    const double tolerance = 1e-3 + 7.4948 / (2 * 3.14159265) * 2.0 / decoded.intensity[i];
    EXPECT_NEAR(decoded.points[i].norm(), frame.points[i].norm(), tolerance) << i;
  }
  EXPECT_GT(compared, frame.CountValid() * 9 / 10);
  const CliRun two = RunFacet("tof decode " + join(f20) + join(f16) +
                              "--frequency 20e6 --frequency 16e6 -o " + pcd.string() + " --json");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NEAR(nlohmann::json::parse(two.out)["unambiguous_range_m"].get<double>(), 37.47, 0.01);
  // Bad input: three images, images of two sizes, a size without a camera preset.
  EXPECT_EQ(RunFacet("tof decode " + f20[0] + " " + f20[1] + " " + f20[2] + " -o " + pcd.string()).exit_code,
            2);
  io::WriteFileAtomically(dir / "small.png", io::EncodePng16({2, 2, {1, 2, 3, 4}}));
  const std::string small = (dir / "small.png").string();
  const CliRun mismatched =
      RunFacet("tof decode " + f20[0] + " " + f20[1] + " " + f20[2] + " " + small + " -o " + pcd.string());
  EXPECT_EQ(mismatched.exit_code, 2);
  EXPECT_NE(mismatched.err.find("small.png"), std::string::npos) << mismatched.err;
  EXPECT_EQ(RunFacet("tof decode " + small + " " + small + " " + small + " " + small + " -o " + pcd.string())
                .exit_code,
            2);
  EXPECT_EQ(RunFacet("tof decode " + join(f20) + "--frequency 0 -o " + pcd.string()).exit_code, 2);
}

}  // namespace
}  // namespace facet::testing
