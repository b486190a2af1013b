// `facet register` through the binary: two simulated SR-3000 frames of the room, their relative
// pose from the simulator's poses.txt (TUM lines: t tx ty tz qx qy qz qw of the camera in the world).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "facet/core/pose.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

std::vector<Pose3> ReadTum(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Pose3> poses;
  double t, x, y, z, qx, qy, qz, qw;
  while (in >> t >> x >> y >> z >> qx >> qy >> qz >> qw)
    poses.emplace_back(Eigen::Quaterniond(qw, qx, qy, qz).normalized(), Eigen::Vector3d(x, y, z));
  return poses;
}

TEST(RegisterCli, RecoversTheSimulatedMotionAndReportsBadInput) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene room --frames 4 -o " + dir.string()).exit_code, 0);
  const auto poses = ReadTum(dir / "poses.txt");
  ASSERT_EQ(poses.size(), 4u);
  const Pose3 truth = poses[2].Inverse() * poses[3];  // T_target_source, target = frame 2
  const std::string source = (dir / "frame_000003.pcd").string(), target = (dir / "frame_000002.pcd").string();
  for (const char* method : {"icp", "point-to-plane", "gicp"}) {
    SCOPED_TRACE(method);
    const CliRun run = RunFacet("register " + source + " " + target + " --method " + method + " --json");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json j = nlohmann::json::parse(run.out);
    for (const char* key : {"translation", "quaternion", "converged", "rmse", "inliers", "time_ms"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j["converged"].get<bool>()) << j.dump();
    // The symmetry check scored the result against its quarter-turn alternatives: the true
    // motion fits more of the source than any of them (0 = no alternative settled).
    EXPECT_GT(j["fit_share"].get<double>(), j["alternative_fit_share"].get<double>()) << j.dump();
    EXPECT_LE(j["fit_share"].get<double>(), 1.0);
    const auto t = j["translation"], q = j["quaternion"];
    const Pose3 got(Eigen::Quaterniond(q[3], q[0], q[1], q[2]), Eigen::Vector3d(t[0], t[1], t[2]));
    // Point to point is biased by the two scans sampling the walls at different places under
    // 1–2 cm of noise (its fixed point sits a few centimetres off); point to plane is not.
    const bool to_plane = std::string(method) != "icp";  // point to plane, and GICP (plane to plane)
    EXPECT_LT(TranslationDistanceBetween(got, truth), to_plane ? 0.02 : 0.05);
    EXPECT_LT(RotationAngleBetween(got, truth), to_plane ? 0.01 : 0.02);
  }
  // The voxel-plane search, auto (the planes, else the kd-tree) and the projective search recover
  // the same motion (the point-to-plane bounds above).
  for (const char* search : {"voxel-planes", "auto", "projective"}) {
    SCOPED_TRACE(search);
    const CliRun fast = RunFacet("register " + source + " " + target + " --search " + search + " --json");
    ASSERT_EQ(fast.exit_code, 0) << fast.err;
    const nlohmann::json jf = nlohmann::json::parse(fast.out);
    EXPECT_TRUE(jf["converged"].get<bool>()) << jf.dump();
    // The simulator's PCD keeps the image (WIDTH × HEIGHT, VIEWPOINT): the projective search runs.
    if (std::string(search) == "projective") {
      EXPECT_EQ(jf["target_search"], "projective") << jf.dump();
    }
    const Pose3 got_fast(Eigen::Quaterniond(jf["quaternion"][3], jf["quaternion"][0], jf["quaternion"][1],
                                            jf["quaternion"][2]),
                         Eigen::Vector3d(jf["translation"][0], jf["translation"][1], jf["translation"][2]));
    EXPECT_LT(TranslationDistanceBetween(got_fast, truth), 0.02);
    EXPECT_LT(RotationAngleBetween(got_fast, truth), 0.01);
  }
  {  // an unknown search: exit 2, the message names the flag, the value and every choice
    const CliRun bad = RunFacet("register " + source + " " + target + " --search nope");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("--search wants kd-tree, voxel-planes, auto or projective, got 'nope'"), std::string::npos)
        << bad.err;
  }
  // A start far off is reported, not hidden: 'converged' must not be true at a wrong pose.
  const CliRun far = RunFacet("register " + source + " " + target + " --init \"30 0 0 0 0 0 1\" --json");
  ASSERT_EQ(far.exit_code, 0) << far.err;
  EXPECT_FALSE(nlohmann::json::parse(far.out)["converged"].get<bool>());
  EXPECT_EQ(RunFacet("register " + source + " " + target + " --init \"1 2 3\"").exit_code, 2);
  EXPECT_EQ(RunFacet("register " + source + " " + target + " --method nope").exit_code, 2);
  EXPECT_EQ(RunFacet("register " + source + " /nonexistent.pcd").exit_code, 2);
}

}  // namespace
}  // namespace facet::testing
