// `facet classify train | apply` and `facet eval classification` through the binary, on simulated
// field rows with a fence (ground = surface, plants = vegetation, posts and wires = linear): train
// on one layout, test on another. Density 1 (not the 2 of docs/classification.md) keeps the
// 1.4 m and 2 m radius searches of the multi-scale features within a few seconds.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

/// The simulator's SurfaceClass ids (as in config/label-maps/simulator-3class.txt).
std::string WriteSimulatorMap(const std::filesystem::path& dir) {
  const auto path = dir / "simulator-3class.txt";
  std::ofstream(path) << "# sensor::SurfaceClass\n1 surface\n2 linear\n3 vegetation\n";
  return path.string();
}

std::string Simulate(const std::filesystem::path& dir, int seed) {
  const auto out = dir / ("seed" + std::to_string(seed));
  const CliRun run = RunFacet("simulate --sensor laser3d --scene field-fence --density 1 --frames 1 --seed " +
                              std::to_string(seed) + " -o " + out.string());
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return (out / "frame_000000.pcd").string();
}

TEST(ClassifyCli, TrainApplyEvalOnSimulatedFieldWithFence) {
  const auto dir = ScratchDir();
  const std::string train = Simulate(dir, 1), test = Simulate(dir, 2), kSimulatorMap = WriteSimulatorMap(dir);
  const std::string model = (dir / "m.model").string(), out = (dir / "out.pcd").string();
  const CliRun t =
      RunFacet("classify train " + train + " --labels-field class --label-map " + kSimulatorMap +
               " --scale multi-joint --max-points 3000 --max-samples 2000 -o " + model + " --json");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto tj = nlohmann::json::parse(t.out);
  EXPECT_GT(tj["samples"]["surface"].get<int>(), 1000);
  EXPECT_GT(tj["samples"]["vegetation"].get<int>(), 1000);
  EXPECT_GT(tj["samples"]["linear"].get<int>(), 200);  // 287 fence samples at density 1
  const CliRun a = RunFacet("classify apply " + test + " --model " + model + " -o " + out + " --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_GT(nlohmann::json::parse(a.out)["scale_status"]["invalid_point"].get<int>(), 0);  // no-return rays
  const CliRun e = RunFacet("eval classification --pred " + out + " --gt " + test +
                            " --gt-field class --label-map " + kSimulatorMap + " --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto ej = nlohmann::json::parse(e.out);
  // The target, per class, with the naive-Bayes combination of the default radii 0.1…2 m
  // (the most-confident-radius rule of seed 002 §4.5 reaches about 0.63 for linear here).
  for (const char* name : {"surface", "vegetation", "linear"})
    EXPECT_GE(ej["classes"][name]["recall"].get<double>(), 0.9) << name << ": " << ej.dump();
  EXPECT_EQ(ej["confusion"].size(), 3u);
  // Seed 002's evaluation on 10 cm voxels: fewer entries than points, the same classes present.
  const CliRun ev = RunFacet("eval classification --pred " + out + " --gt " + test + " --gt-field class --label-map " +
                             kSimulatorMap + " --voxel 0.1 --json");
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  const auto vj = nlohmann::json::parse(ev.out);
  EXPECT_EQ(vj["unit"], "voxels");
  EXPECT_GT(vj["evaluated"].get<int>(), 100);
  EXPECT_LT(vj["evaluated"].get<int>(), ej["evaluated"].get<int>());
  for (const char* name : {"surface", "vegetation", "linear"}) EXPECT_GT(vj["classes"][name]["truth"].get<int>(), 0);
  EXPECT_EQ(RunFacet("eval classification --pred " + out + " --gt " + test + " --voxel -1").exit_code, 2);

  // Bad input: unreadable / mismatched models, missing fields, bad options.
  std::ofstream(dir / "junk.model") << "ply\n";
  const CliRun junk =
      RunFacet("classify apply " + test + " --model " + (dir / "junk.model").string() + " -o " + out);
  EXPECT_EQ(junk.exit_code, 2);
  EXPECT_NE(junk.err.find("junk.model:1: expected 'facet-classify-model'"), std::string::npos) << junk.err;
  std::ofstream(dir / "v9.model") << "facet-classify-model 9\n";
  const CliRun v9 =
      RunFacet("classify apply " + test + " --model " + (dir / "v9.model").string() + " -o " + out);
  EXPECT_EQ(v9.exit_code, 2);
  EXPECT_NE(v9.err.find("version 9 is not supported"), std::string::npos) << v9.err;
  EXPECT_EQ(RunFacet("classify apply " + test + " --model /nonexistent.model -o " + out).exit_code, 2);
  const CliRun field = RunFacet("classify train " + train + " --labels-field nope -o " + model);
  EXPECT_EQ(field.exit_code, 2);
  EXPECT_NE(field.err.find("no integer field 'nope'"), std::string::npos) << field.err;
  EXPECT_EQ(RunFacet("classify train " + train + " --labels-field class --scale huge -o " + model).exit_code,
            2);
  EXPECT_EQ(RunFacet("classify train " + train + " --labels-field class --neighborhoods mesh -o " + model).exit_code,
            2);
  EXPECT_EQ(RunFacet("classify train " + train + " --labels-field class --neighborhoods grid --grid-cells 1 -o " +
                     model)
                .exit_code,
            2);
  EXPECT_EQ(RunFacet("eval classification --pred " + out + " --pred-field nope --gt " + test).exit_code, 2);
  std::ofstream(dir / "bad-map.txt") << "1 trees\n";
  const CliRun map = RunFacet("eval classification --pred " + out + " --gt " + test +
                              " --gt-field class --label-map " + (dir / "bad-map.txt").string());
  EXPECT_EQ(map.exit_code, 2);
  EXPECT_NE(map.err.find("bad-map.txt:1: unknown class 'trees'"), std::string::npos) << map.err;
}

// seed 002 §3.1.4 through the binary: simulate with the true normals, estimate d1 and d2, use them.
TEST(ClassifyCli, CalibrateOnSimulatedTrueNormals) {
  const auto dir = ScratchDir();
  const auto sim = dir / "sim";
  const CliRun s = RunFacet("simulate --sensor laser3d --scene field-fence --true-normals -o " + sim.string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const std::string cloud = (sim / "frame_000000.pcd").string();
  const CliRun c = RunFacet("classify calibrate " + cloud + " --queries 1500 --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_GT(j["rows"].get<int>(), 1000);
  EXPECT_EQ(j["clouds"][0]["rows"], j["rows"]);
  ASSERT_TRUE(j["ransac"]["usable"].get<bool>()) << j.dump();
  EXPECT_GE(j["ransac"]["inliers"].get<int>(), j["least_squares"]["inliers"].get<int>());
  const double d1 = j["ransac"]["d1"].get<double>(), d2 = j["ransac"]["d2"].get<double>();
  EXPECT_GE(d2, 0.0);
  // The fitted constants are accepted by train (a cloud with the labels and normals fields).
  const CliRun t = RunFacet("classify train " + cloud + " --labels-field class --max-points 500 --d1 " +
                            std::to_string(d1) + " --d2 " + std::to_string(d2) + " -o " + (dir / "m.model").string());
  EXPECT_EQ(t.exit_code, 0) << t.err;
  // Bad input: a cloud without normals names itself; a non-positive d1 names the field.
  const std::string plain = Simulate(dir, 1);
  const CliRun none = RunFacet("classify calibrate " + plain);
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find(plain + ": no known normals"), std::string::npos) << none.err;
  const CliRun bad = RunFacet("classify train " + cloud + " --labels-field class --d1 -1 -o " + (dir / "x.model").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("d1"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace facet::testing
