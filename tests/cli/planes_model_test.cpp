// End-to-end tests of `facet planes`, `facet eval segmentation`, `facet model` and `facet mesh`
// through the binary, on a simulated SR-3000 room (its ground truth is the plane_id field).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "facet/io/pcd.hpp"
#include "facet/io/ply.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

class PlanesCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(ScratchDir());
    const CliRun sim = RunFacet("simulate --sensor sr3000 --scene room --seed 3 -o " + dir_->string());
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Frame() { return (*dir_ / "frame_000000.pcd").string(); }
  static std::filesystem::path* dir_;
};
std::filesystem::path* PlanesCli::dir_ = nullptr;

TEST_F(PlanesCli, JsonLabelsAndEvaluation) {
  const auto labels = *dir_ / "labels.pcd";
  const auto image = *dir_ / "planes.png";
  const nlohmann::json j = Json(RunFacet("planes " + Frame() + " --labels-out " + labels.string() +
                                         " --image-out " + image.string() + " --json"));
  ASSERT_TRUE(std::filesystem::exists(image));
  EXPECT_GT(std::filesystem::file_size(image), 100u);
  ASSERT_GE(j.at("planes").size(), 4u);
  for (const auto& p : j.at("planes")) {
    for (const char* key : {"id", "normal", "d", "points", "mse"}) EXPECT_TRUE(p.contains(key)) << key;
    EXPECT_EQ(p.at("normal").size(), 3u);
  }
  EXPECT_TRUE(j.at("unexplained").is_number_unsigned());
  EXPECT_GT(j.at("time_ms").get<double>(), 0.0);
  EXPECT_TRUE(j.at("noise_model").is_null()) << "the default uses the fixed thresholds";

  const PointCloud in = io::ReadPcd(Frame());
  const PointCloud out = io::ReadPcd(labels);
  EXPECT_EQ(out.width, in.width);
  EXPECT_EQ(out.height, in.height);
  ASSERT_EQ(out.labels.size(), in.size());

  const nlohmann::json e = Json(RunFacet("eval segmentation --pred " + labels.string() + " --gt " + Frame() +
                                         " --gt-field plane_id --json"));
  EXPECT_GE(e.at("correct").get<int>(), 4) << e.dump();
}

TEST_F(PlanesCli, CellGrowerFindsTheRoomsPlanes) {
  const auto labels = *dir_ / "labels_cells.pcd";
  const nlohmann::json j = Json(RunFacet("planes " + Frame() + " --cells --labels-out " + labels.string() + " --json"));
  EXPECT_GE(j.at("planes").size(), 4u);
  const nlohmann::json e = Json(RunFacet("eval segmentation --pred " + labels.string() + " --gt " + Frame() +
                                         " --gt-field plane_id --json"));
  EXPECT_GE(e.at("correct").get<int>(), 4) << e.dump();
  EXPECT_EQ(RunFacet("planes " + Frame() + " --cells --method ransac-icp").exit_code, 2);
}

TEST_F(PlanesCli, EstimatedNoiseIsReported) {
  const nlohmann::json j = Json(RunFacet("planes " + Frame() + " --noise auto --json"));
  ASSERT_TRUE(j.at("noise_model").is_object());
  const double a = j["noise_model"]["a_m"], b = j["noise_model"]["b"], c = j["noise_model"]["c_per_m"];
  const double sigma_3m = a + (b + 3.0 * c) * 3.0;
  EXPECT_GT(sigma_3m, 0.001);  // the SR-3000 simulation has millimetres to centimetres of noise
  EXPECT_LT(sigma_3m, 0.03);
  EXPECT_GE(j.at("planes").size(), 4u);
}

TEST_F(PlanesCli, ANamedNoiseModelIsCheckedAgainstTheCloud) {
  // The simulated SR-3000 is less noisy than the tof model: no warning, the ratio reported.
  const CliRun sim = RunFacet("planes " + Frame() + " --noise tof --json");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const nlohmann::json j = nlohmann::json::parse(sim.out);
  ASSERT_TRUE(j.contains("noise_check")) << j.dump();
  EXPECT_FALSE(j["noise_check"]["underestimates"].get<bool>()) << j.dump();
  EXPECT_LT(j["noise_check"]["ratio"].get<double>(), 1.5);
  EXPECT_FALSE(Json(RunFacet("planes " + Frame() + " --noise auto --json")).contains("noise_check"))
      << "an estimated model is not checked against its own estimate";
  EXPECT_FALSE(Json(RunFacet("planes " + Frame() + " --json")).contains("noise_check"));
}

TEST(PlanesCliReal, TheTofModelIsReportedBelowRealSr4000Noise) {
  // The VRO SR4000 frames are several times noisier than the SR-3000 model of seed 000's paper.
  FACET_REQUIRE_SHARED(frame, "sr4000-tof-frames/VRO/Translation/Y3/frm_0001.dat");
  const CliRun json = RunFacet("planes " + frame.string() + " --noise tof --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_TRUE(j.at("noise_check").at("underestimates").get<bool>()) << j.dump();
  EXPECT_GT(j["noise_check"]["ratio"].get<double>(), 2.0);
  const CliRun text = RunFacet("planes " + frame.string() + " --noise tof");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("warning: the tof noise model underestimates"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("--noise auto"), std::string::npos);
}

TEST_F(PlanesCli, BadOptionsAreUsageErrors) {
  EXPECT_EQ(RunFacet("planes " + Frame() + " --method nope").exit_code, 2);
  EXPECT_EQ(RunFacet("planes " + Frame() + " --noise loud").exit_code, 2);
  EXPECT_EQ(RunFacet("planes " + Frame() + " --method ransac-icp --gamma 0.1").exit_code, 2);
  const CliRun negative = RunFacet("planes " + Frame() + " --delta -1 --json");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.out.find("delta"), std::string::npos) << negative.out;
}

TEST_F(PlanesCli, LocalOffsetsNeedANoiseModelAndThePixelOrRansacMethods) {
  for (const char* method : {"grow", "ransac-icp"}) {
    const CliRun run = RunFacet("planes " + Frame() + " --method " + method + " --noise tof --local-offsets --json");
    ASSERT_EQ(run.exit_code, 0) << method << ": " << run.err;
    EXPECT_GE(nlohmann::json::parse(run.out).at("planes").size(), 4u) << method;
  }
  // The Kinect room's table top takes its edge faces without the test; with it they come apart.
  const auto kinect = *dir_ / "kinect";
  ASSERT_EQ(RunFacet("simulate --sensor kinect --scene room --seed 7 -o " + kinect.string()).exit_code, 0);
  const std::string room = (kinect / "frame_000000.pcd").string();
  const std::size_t without = Json(RunFacet("planes " + room + " --noise kinect --json")).at("planes").size();
  const std::size_t with =
      Json(RunFacet("planes " + room + " --noise kinect --local-offsets --json")).at("planes").size();
  EXPECT_GT(with, without);
  EXPECT_EQ(RunFacet("planes " + Frame() + " --local-offsets").exit_code, 2) << "the fixed thresholds have no noise";
  EXPECT_EQ(RunFacet("planes " + Frame() + " --noise tof --cells --local-offsets").exit_code, 2);
  EXPECT_EQ(RunFacet("planes " + Frame() + " --noise tof --method grow-largest --local-offsets").exit_code, 2);
}

TEST_F(PlanesCli, ModelAndMesh) {
  const auto model = *dir_ / "model.ply", polygons = *dir_ / "polygons.json", mesh = *dir_ / "raw.ply";
  const nlohmann::json j = Json(RunFacet("model " + Frame() + " -o " + model.string() + " --polygons " +
                                         polygons.string() + " --json"));
  for (const char* key : {"polygons", "triangles", "compression_rate", "rms_error_m", "time_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j.at("compression_rate").get<double>(), 0.9);
  EXPECT_TRUE(std::filesystem::exists(model));
  EXPECT_TRUE(std::filesystem::exists(polygons));
  EXPECT_EQ(RunFacet("mesh " + Frame() + " -o " + mesh.string()).exit_code, 0);
  // Seed 001's reduction: the raw mesh (the one facet mesh writes) against the polygons plus the
  // raw triangles outside every modelled plane; the simulated room's planes cover almost all of it.
  const std::size_t raw_triangles = io::ReadPlyMesh(mesh.string()).triangles.size();
  EXPECT_EQ(j.at("raw_triangles").get<std::size_t>(), raw_triangles);
  const double unapproximated = j.at("unapproximated_triangles").get<double>();
  EXPECT_GT(unapproximated, 0.0);  // the table's legs and the room's corners are no plane
  EXPECT_DOUBLE_EQ(j.at("reduction").get<double>(),
                   1.0 - (j.at("polygons").get<double>() + unapproximated) / static_cast<double>(raw_triangles));
  EXPECT_GT(j.at("reduction").get<double>(), 0.9);
  // A picture of the model needs the input's camera: an unorganized cloud is a usage error.
  const auto xyz = *dir_ / "cloud.xyz";
  ASSERT_EQ(RunFacet("convert " + Frame() + " " + xyz.string()).exit_code, 0);
  const CliRun no_camera = RunFacet("model " + xyz.string() + " -o " + (*dir_ / "m2.ply").string() +
                                    " --image-out " + (*dir_ / "m2.png").string());
  EXPECT_EQ(no_camera.exit_code, 2);
  EXPECT_NE(no_camera.err.find("camera"), std::string::npos) << no_camera.err;
  // An unorganized cloud has no raw mesh: no reduction (null), never a made-up number.
  const nlohmann::json u = Json(RunFacet("model " + xyz.string() + " -o " + (*dir_ / "m3.ply").string() + " --json"));
  EXPECT_EQ(u.at("raw_triangles").get<int>(), 0);
  EXPECT_TRUE(u.at("reduction").is_null());
  EXPECT_GT(std::filesystem::file_size(mesh), 1000u);
}

// facet model --noise: the noise-aware thresholds of facet planes --noise. On the simulated Kinect
// room the Kinect model explains the far, noisy walls that the paper's fixed ε and γ partly leave
// out (docs/planes.md: 99.6 % against 90.4 % of the points; here 99.6 % against 91.2 % modelled;
// the fixed run is not repeated here, it costs ~20 s under the sanitizers).
TEST(ModelCli, NoiseAwareModelOfAKinectFrame) {
  const auto dir = ScratchDir();
  ASSERT_EQ(RunFacet("simulate --sensor kinect --scene room -o " + dir.string()).exit_code, 0);
  const std::string frame = (dir / "frame_000000.pcd").string(), model = (dir / "m.ply").string();
  const nlohmann::json aware = Json(RunFacet("model " + frame + " --noise kinect -o " + model + " --json"));
  EXPECT_EQ(aware.at("noise"), "kinect");
  EXPECT_GT(aware.at("modelled_points").get<double>(), 0.97 * aware.at("input_points").get<double>());
  const CliRun bad = RunFacet("model " + frame + " --noise sonar -o " + model);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--noise"), std::string::npos) << bad.err;
}

// facet model DIR --merge: the frames of a simulated sequence merged into one model by their poses.
TEST(ModelMapCli, MergesTheFramesPolygonsAndRejectsBadFolders) {
  const std::filesystem::path scratch = ScratchDir(), dir = scratch / "model_map";
  ASSERT_EQ(RunFacet("simulate --sensor sr3000 --scene room --frames 4 --seed 5 -o " + dir.string()).exit_code, 0);
  const auto model = dir / "map_model.ply", polygons = dir / "map_polygons.json";
  const nlohmann::json j = Json(RunFacet("model " + dir.string() + " --merge -o " + model.string() + " --polygons " +
                                         polygons.string() + " --json"));
  EXPECT_EQ(j.at("frames").get<int>(), 4);
  EXPECT_EQ(j.at("merge_status").get<std::string>(), "ok");
  for (const char* key : {"polygons", "triangles", "compression_rate", "rms_error_m", "time_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  // Every wall, floor and ceiling is seen in all four frames: far fewer polygons after merging.
  EXPECT_GT(j.at("merged_groups").get<int>(), 3);
  EXPECT_LT(j.at("polygons").get<double>(), 0.5 * j.at("input_polygons").get<double>());
  EXPECT_LT(j.at("rms_error_m").get<double>(), 0.03);
  // Seed 001's reduction over the map: four frames' raw triangles against the merged polygons.
  EXPECT_GT(j.at("raw_triangles").get<double>(), 4 * 30000.0);
  EXPECT_GT(j.at("reduction").get<double>(), 0.9);
  EXPECT_TRUE(std::filesystem::exists(model));
  EXPECT_TRUE(std::filesystem::exists(polygons));
  // A folder without --merge, a folder without poses.txt, and one pose too few: usage errors.
  EXPECT_EQ(RunFacet("model " + dir.string() + " -o " + model.string()).exit_code, 2);
  const std::filesystem::path bare = scratch / "model_map_bare";
  std::filesystem::create_directories(bare);
  std::filesystem::copy_file(dir / "frame_000000.pcd", bare / "frame_000000.pcd",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove(bare / "poses.txt");
  const CliRun no_poses = RunFacet("model " + bare.string() + " --merge -o " + model.string());
  EXPECT_EQ(no_poses.exit_code, 2);
  EXPECT_NE(no_poses.err.find("poses.txt"), std::string::npos) << no_poses.err;
  std::filesystem::copy_file(dir / "frame_000001.pcd", bare / "frame_000001.pcd",
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::ifstream in(dir / "poses.txt");
    std::string first;
    std::getline(in, first);
    std::ofstream(bare / "poses.txt") << first << "\n";
  }
  const CliRun short_poses = RunFacet("model " + bare.string() + " --merge -o " + model.string());
  EXPECT_EQ(short_poses.exit_code, 2);
  EXPECT_NE(short_poses.err.find("1 poses for 2 frames"), std::string::npos) << short_poses.err;
}

}  // namespace
}  // namespace facet::testing
