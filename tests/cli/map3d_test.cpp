// `facet map3d` through the binary on the simulated corridor with both lasers (seed 001 §2.3).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "facet/io/ply.hpp"
#include "support/test_data.hpp"

namespace facet::testing {
namespace {

class Map3dCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = ScratchDir();
    ASSERT_EQ(RunFacet("simulate --sensor laser2d --up-laser --scene corridor --frames 150 -o " + dir_.string()).exit_code, 0);
  }
  static inline std::filesystem::path dir_;
};

TEST_F(Map3dCli, CorridorModelWithOpenDoorway) {
  const std::string model = (dir_ / "model.ply").string(), raw = (dir_ / "raw.ply").string();
  const auto r = Json(RunFacet("map3d " + dir_.string() + " -o " + model + " --raw-mesh " + raw + " --json"));
  EXPECT_EQ(r["scans"], 150);
  EXPECT_EQ(r["sweep_rows"], 150);
  EXPECT_EQ(r["dropped_time"], 0);
  // Left wall, right wall and ceiling at least; the model is far smaller than the sweep.
  EXPECT_GE(r["planes"].get<int>(), 3);
  EXPECT_GE(r["polygons"].get<int>(), 3);
  EXPECT_GT(r["compression_rate"].get<double>(), 0.9);
  EXPECT_LT(r["rms_error_m"].get<double>(), 0.03);
  const TriangleMesh m = io::ReadPlyMesh(model);
  EXPECT_GT(m.triangles.size(), 3u);
  // The corridor is 2 m wide (2.2 m from door leaf to door leaf: 0.1 m recesses), 2.5 m high.
  const BoundingBox box = m.vertices.Bounds();
  EXPECT_NEAR(box.max.y() - box.min.y(), 2.2, 0.1);
  EXPECT_NEAR(box.max.z(), 2.5, 0.1);
  // Raw mesh: the open doorway of the left wall (x in [2.05, 2.95], z < 2 m) has no triangle
  // in the wall plane, while the wall beside it does.
  const TriangleMesh mesh = io::ReadPlyMesh(raw);
  ASSERT_GT(mesh.triangles.size(), 1000u);
  // Seed 001's reduction, counted on this raw mesh: at least the paper's 84 %. Seed 000's
  // thresholds grew one strip per scan here (133 planes, reduction 0.10; docs/scanmatch.md).
  EXPECT_EQ(r["raw_triangles"].get<std::size_t>(), mesh.triangles.size());
  EXPECT_GT(r["reduction"].get<double>(), 0.84);
  EXPECT_LE(r["planes"].get<int>(), 10);
  // The model keeps the doorway open too: no model triangle in the left wall's plane covers it,
  // while the wall beside it is covered.
  const auto covered = [&m](float x, float z) {
    for (const auto& t : m.triangles) {
      const Eigen::Vector3f a = m.vertices.points[t[0]], b = m.vertices.points[t[1]], c = m.vertices.points[t[2]];
      if (std::abs((b - a).cross(c - a).normalized().y()) < 0.9f || std::abs((a.y() + b.y() + c.y()) / 3 - 1.0f) > 0.08f)
        continue;
      const auto side = [&](const Eigen::Vector3f& p, const Eigen::Vector3f& q) {
        return (q.x() - p.x()) * (z - p.z()) - (q.z() - p.z()) * (x - p.x());
      };
      const float s1 = side(a, b), s2 = side(b, c), s3 = side(c, a);
      if ((s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0)) return true;
    }
    return false;
  };
  std::size_t door_covered = 0, wall_covered = 0;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 8; ++k) {
      const float z = 0.4f + 1.5f * static_cast<float>(k) / 7.0f;
      door_covered += covered(2.15f + 0.7f * static_cast<float>(i) / 7.0f, z) ? 1 : 0;
      wall_covered += covered(1.0f + 0.8f * static_cast<float>(i) / 7.0f, z) ? 1 : 0;
    }
  EXPECT_EQ(door_covered, 0u);
  EXPECT_GT(wall_covered, 40u);
  std::size_t in_door = 0, beside = 0;
  for (const auto& t : mesh.triangles) {
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    for (const auto i : t) c += mesh.vertices.points[i] / 3.0f;
    if (c.y() < 0.95f || c.y() > 1.05f || c.z() < 0.4f || c.z() > 1.9f) continue;
    if (c.x() > 2.15f && c.x() < 2.85f) ++in_door;
    if (c.x() > 1.0f && c.x() < 1.8f) ++beside;
  }
  EXPECT_EQ(in_door, 0u);
  EXPECT_GT(beside, 50u);
}

TEST_F(Map3dCli, BadInput) {
  const std::string model = (dir_ / "bad.ply").string();
  // A log without a second laser stream, a missing folder, a wrong extension: exit 2, no output.
  EXPECT_EQ(RunFacet("map3d " + (dir_ / "scans.log").string() + " -o " + model).exit_code, 2);
  EXPECT_EQ(RunFacet("map3d " + (dir_ / "missing").string() + " -o " + model).exit_code, 2);
  EXPECT_EQ(RunFacet("map3d " + dir_.string() + " -o " + (dir_ / "m.obj").string()).exit_code, 2);
  EXPECT_EQ(RunFacet("map3d " + dir_.string() + " --odometry noisy -o " + model).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(model));
  // Upward scans from another time span cannot be placed: exit 2 naming the file.
  const std::filesystem::path late = dir_ / "late.log";
  {
    std::ofstream f(late);
    f << "FLASER 3 1.0 1.0 1.0 0 0 0 0 0 0 1000.0 host 1000.0\n";
  }
  const auto run = RunFacet("map3d " + dir_.string() + " --up " + late.string() + " -o " + model);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("late.log"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(model));
}

}  // namespace
}  // namespace facet::testing
