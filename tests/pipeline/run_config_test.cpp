#include "facet/pipeline/run_config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "facet/core/error.hpp"
#include "support/test_data.hpp"

namespace facet::pipeline {
namespace {

std::string ErrorOf(const nlohmann::json& j) {
  try {
    RunConfigFromJson(j, "cfg.json");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, DefaultsComeFromTheConfigStructs) {
  const nlohmann::json j = DefaultRunConfigJson();
  EXPECT_DOUBLE_EQ(j["planes"]["thresholds"]["delta_m"].get<double>(), GrowThresholds{}.delta_m);
  EXPECT_DOUBLE_EQ(j["planes"]["thresholds"]["gamma_m"].get<double>(), GrowThresholds{}.gamma_m);
  EXPECT_EQ(j["planes"]["thresholds"]["theta"].get<std::size_t>(), GrowThresholds{}.theta);
  EXPECT_EQ(j["planes"]["method"], "grow");
  EXPECT_EQ(j["polygons"]["outline"]["method"], "concave");
  EXPECT_DOUBLE_EQ(j["sequence"]["icp"]["max_correspondence_m"].get<double>(),
                   registration::IcpConfig{}.max_correspondence_m);
  EXPECT_EQ(j["sequence"]["icp"]["metric"], "point-to-plane");
}

TEST(RunConfig, RoundTripsEveryKey) {
  RunConfig c;
  c.planes.method = PlaneMethod::kRansacIcp;
  c.planes.noise = NoiseSource::kKinect;
  c.planes.thresholds.gamma_m = 0.02;
  c.planes.ransac_icp.min_points = 77;
  c.polygons.outline.method = polygon::OutlineMethod::kConvex;
  c.polygons.mesh.surface = polygon::SurfaceKind::kQuadtree;
  c.sequence.icp.metric = registration::IcpMetric::kPointToPoint;
  c.sequence.icp.kernel = registration::RobustKernel::kTukey;
  c.report.max_viewer_points = 5000;
  const nlohmann::json j = RunConfigToJson(c);
  const RunConfig back = RunConfigFromJson(j, "x");
  EXPECT_EQ(RunConfigToJson(back), j);
  EXPECT_EQ(back.planes.method, PlaneMethod::kRansacIcp);
  EXPECT_EQ(back.planes.ransac_icp.min_points, 77u);
  EXPECT_DOUBLE_EQ(back.planes.thresholds.gamma_m, 0.02);
  EXPECT_EQ(back.sequence.icp.kernel, registration::RobustKernel::kTukey);
}

TEST(RunConfig, APartialFileKeepsTheOtherDefaults) {
  const RunConfig c = RunConfigFromJson(nlohmann::json::parse(R"({"planes":{"thresholds":{"theta":250}}})"), "x");
  EXPECT_EQ(c.planes.thresholds.theta, 250u);
  EXPECT_DOUBLE_EQ(c.planes.thresholds.delta_m, GrowThresholds{}.delta_m);
  EXPECT_EQ(RunConfigToJson(RunConfigFromJson(nlohmann::json::object(), "x")), DefaultRunConfigJson());
}

TEST(RunConfig, SequencesCanUseGeneralizedIcp) {
  const RunConfig c =
      RunConfigFromJson(nlohmann::json::parse(R"({"sequence":{"icp":{"metric":"gicp"}}})"), "x");
  EXPECT_EQ(c.sequence.icp.metric, registration::IcpMetric::kPlaneToPlane);
  EXPECT_EQ(RunConfigToJson(c)["sequence"]["icp"]["metric"], "gicp");
}

TEST(RunConfig, ErrorsNameTheFileAndTheKeyPath) {
  EXPECT_NE(ErrorOf(nlohmann::json::parse(R"({"planes":{"thresholds":{"gama_m":0.1}}})"))
                .find("cfg.json:planes.thresholds.gama_m: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(nlohmann::json::parse(R"({"planes":{"thresholds":{"gamma_m":"big"}}})"))
                .find("planes.thresholds.gamma_m: expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(nlohmann::json::parse(R"({"planes":{"method":"magic"}})")).find("expected one of grow"),
            std::string::npos);
  EXPECT_NE(ErrorOf(nlohmann::json::parse(R"({"planes":{"thresholds":{"theta":-3}}})")).find("non-negative integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf(nlohmann::json::parse(R"({"report":[]})")).find("report: expected an object"), std::string::npos);
  EXPECT_NE(ErrorOf(nlohmann::json::parse(R"({"extra":1})")).find("cfg.json:extra: unknown key"), std::string::npos);
}

TEST(RunConfig, OutOfRangeValuesAreRejected) {
  EXPECT_THROW(RunConfigFromJson(nlohmann::json::parse(R"({"planes":{"thresholds":{"gamma_m":-1}}})"), "x"),
               std::invalid_argument);
  EXPECT_THROW(RunConfigFromJson(nlohmann::json::parse(R"({"evaluation":{"tolerance":0.3}})"), "x"),
               std::invalid_argument);
  EXPECT_THROW(RunConfigFromJson(nlohmann::json::parse(R"({"sequence":{"map_voxel_m":0}})"), "x"),
               std::invalid_argument);
}

TEST(RunConfig, AFileThatIsNotJsonNamesTheByte) {
  const auto path = facet::testing::ScratchDir() / "bad.json";
  std::ofstream(path) << "{\"planes\": {\"method\": }";
  try {
    ReadRunConfig(path);
    FAIL() << "expected a FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json:byte"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facet::pipeline
