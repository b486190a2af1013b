// End-to-end tests of `facet label` and `facet refine` on a simulated 3D laser scan of the room.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "cli_runner.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

class SemanticCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(ScratchDir());
    const CliRun sim = RunFacet("simulate --sensor laser3d --scene room --seed 3 -o " + dir_->string());
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Frame() { return (*dir_ / "frame_000000.pcd").string(); }
  static std::string Write(const std::string& name, const std::string& text) {
    const auto p = *dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  static std::filesystem::path* dir_;
};
std::filesystem::path* SemanticCli::dir_ = nullptr;

std::multiset<std::string> Labels(const nlohmann::json& j) {
  std::multiset<std::string> out;
  for (const auto& p : j.at("planes")) out.insert(p.at("label").get<std::string>());
  return out;
}

TEST_F(SemanticCli, LabelJson) {
  const nlohmann::json j = Json(RunFacet("label " + Frame() + " --json"));
  ASSERT_GE(j.at("planes").size(), 5u);
  for (const auto& p : j.at("planes"))
    for (const char* key : {"id", "normal", "d", "points", "label"}) EXPECT_TRUE(p.contains(key)) << key;
  const std::multiset<std::string> labels = Labels(j);
  EXPECT_EQ(labels.count("floor"), 1u);
  EXPECT_EQ(labels.count("ceiling"), 1u);
  EXPECT_GE(labels.count("wall"), 3u);
  EXPECT_EQ(j.at("nofeature").get<std::size_t>(), labels.count("nofeature"));
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_GE(j.at("time_ms").get<double>(), 0.0);
  // The room's open door (0.9 x 2.0 m gap in the x = 6 m wall) is seen from the path's start.
  ASSERT_EQ(j.at("doors").size(), 1u);
  const nlohmann::json& door = j.at("doors")[0];
  EXPECT_EQ(j.at("planes")[door.at("wall_id").get<std::size_t>() - 1].at("label"), "wall");
  EXPECT_NEAR(door.at("width_m").get<double>(), 0.9, 0.11);  // ± 2 raster cells of 5 cm
  EXPECT_NEAR(door.at("height_m").get<double>(), 2.0, 0.11);
  EXPECT_EQ(door.at("center").size(), 3u);
  // The shipped knowledge file gives the same answer as the compiled-in default.
  const nlohmann::json k = Json(RunFacet("label " + Frame() + " --knowledge " + std::string(FACET_SOURCE_DIR) +
                                         "/config/knowledge/indoor.pl --json"));
  EXPECT_EQ(Labels(k), labels);
}

TEST_F(SemanticCli, LabelPlanesJson) {
  const std::string planes = (*dir_ / "planes.json").string();
  ASSERT_EQ(RunFacet("planes " + Frame() + " -o " + planes).exit_code, 0);
  const nlohmann::json j = Json(RunFacet("label " + planes + " --json"));
  const std::multiset<std::string> labels = Labels(j);
  EXPECT_EQ(labels.count("floor"), 1u);
  EXPECT_EQ(labels.count("ceiling"), 1u);
  EXPECT_GE(labels.count("wall"), 3u);
  const nlohmann::json none = Json(RunFacet("label " + Write("none.json", R"({"planes": []})") + " --json"));
  EXPECT_EQ(none.at("status"), "no_planes");
  EXPECT_EQ(none.at("planes").size(), 0u);
}

TEST_F(SemanticCli, LabelBadInput) {
  const CliRun syntax = RunFacet("label " + Frame() + " --knowledge " +
                                 Write("bad.pl", "label(wall).\nparallel(wall, wall\n") + " --json");
  EXPECT_EQ(syntax.exit_code, 2);
  EXPECT_NE(syntax.err.find("bad.pl:2:"), std::string::npos) << syntax.err;
  const CliRun unknown = RunFacet("label " + Frame() + " --knowledge " +
                                  Write("unknown.pl", "label(wall).\nnear(wall, wall).\n"));
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown relation 'near/2'"), std::string::npos) << unknown.err;
  const CliRun up = RunFacet("label " + Frame() + " --up 0,0");
  EXPECT_EQ(up.exit_code, 2);
  EXPECT_NE(up.err.find("--up"), std::string::npos);
  const CliRun centroid = RunFacet("label " + Write("nocentroid.json", R"({"planes":[{"normal":[0,0,1],"d":0,"points":9}]})"));
  EXPECT_EQ(centroid.exit_code, 2);
  EXPECT_NE(centroid.err.find("planes[0].centroid: missing"), std::string::npos) << centroid.err;
  EXPECT_EQ(RunFacet("label " + (*dir_ / "missing.pcd").string()).exit_code, 2);
}

TEST_F(SemanticCli, Refine) {
  for (const char* optimizer : {"powell", "simplex", "lm"}) {
    const std::string model = (*dir_ / (std::string(optimizer) + ".ply")).string();
    const nlohmann::json j = Json(RunFacet("refine " + Frame() + " --optimizer " + optimizer + " -o " + model + " --json"));
    EXPECT_EQ(j.at("optimizer"), optimizer);
    EXPECT_EQ(j.at("status"), "ok");
    EXPECT_LT(j.at("energy_after").get<double>(), j.at("energy_before").get<double>());
    EXPECT_GT(j.at("evaluations").get<std::size_t>(), 0u);
    EXPECT_LT(j.at("max_violation_deg").get<double>(), 0.1);
    EXPECT_GE(j.at("time_ms").get<double>(), 0.0);
    EXPECT_GT(j.at("triangles").get<std::size_t>(), 10u);
    EXPECT_TRUE(std::filesystem::exists(model));
  }
  // The octree mesh: coarser cubes, fewer triangles; the polygon mesh is still there.
  const nlohmann::json fine = Json(RunFacet("refine " + Frame() + " -o " + (*dir_ / "fine.ply").string() + " --json"));
  const nlohmann::json coarse =
      Json(RunFacet("refine " + Frame() + " --cube 0.2 -o " + (*dir_ / "coarse.ply").string() + " --json"));
  EXPECT_EQ(fine.at("mesh"), "cubes");
  EXPECT_EQ(fine.at("cube_m").get<double>(), 0.05);
  EXPECT_EQ(fine.at("mesh_status"), "ok");
  EXPECT_GT(fine.at("cubes").get<std::size_t>(), coarse.at("cubes").get<std::size_t>());
  EXPECT_GT(fine.at("triangles").get<std::size_t>(), 4 * coarse.at("triangles").get<std::size_t>());
  const nlohmann::json poly =
      Json(RunFacet("refine " + Frame() + " --mesh polygons -o " + (*dir_ / "poly.ply").string() + " --json"));
  EXPECT_EQ(poly.at("mesh"), "polygons");
  EXPECT_GT(poly.at("triangles").get<std::size_t>(), 10u);
  for (const char* args : {" --cube 0", " --cube -1", " --mesh voxels"}) {
    const CliRun r = RunFacet("refine " + Frame() + args + " -o " + (*dir_ / "y.ply").string());
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_FALSE(std::filesystem::exists(*dir_ / "y.ply")) << args;
  }
  const CliRun bad = RunFacet("refine " + Frame() + " --optimizer newton -o " + (*dir_ / "x.ply").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--optimizer"), std::string::npos);
}

}  // namespace
}  // namespace facet::testing
