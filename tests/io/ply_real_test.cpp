// PLY reader on the small_gicp scans: they hold exactly the xyz of the fast_gicp PCD files, in
// the same order (gicp-lidar-scan-pair/PROVENANCE.md), so the PCD reader is the oracle.
#include <gtest/gtest.h>

#include "facet/io/pcd.hpp"
#include "facet/io/ply.hpp"
#include "pcd_test_util.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using testing::ExpectSameCloud;
using testing::SameFloat;

TEST(PlyReal, SmallGicpScansEqualThePcdFiles) {
  struct Pair {
    const char* ply;
    const char* pcd;
    std::size_t points;
  };
  for (const Pair& p : {Pair{"small_gicp/source.ply", "data/251371071.pcd", 69792},
                        Pair{"small_gicp/target.ply", "data/251370668.pcd", 69088}}) {
    FACET_REQUIRE_SHARED(ply_path, std::string("gicp-lidar-scan-pair/") + p.ply);
    FACET_REQUIRE_SHARED(pcd_path, std::string("gicp-lidar-scan-pair/") + p.pcd);
    SCOPED_TRACE(p.ply);
    const TriangleMesh mesh = ReadPlyMesh(ply_path);
    const PointCloud& c = mesh.vertices;
    ASSERT_EQ(c.size(), p.points);
    EXPECT_TRUE(mesh.triangles.empty());
    EXPECT_TRUE(c.HasIntensity());  // scalar_intensity
    EXPECT_TRUE(c.extra.empty());
    const PointCloud oracle = ReadPcd(pcd_path);
    ASSERT_EQ(oracle.size(), c.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (int d = 0; d < 3; ++d) differ += SameFloat(c.points[i][d], oracle.points[i][d]) ? 0 : 1;
    EXPECT_EQ(differ, 0u);
    for (PlyEncoding e : {PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian, PlyEncoding::kBinaryBigEndian}) {
      SCOPED_TRACE(static_cast<int>(e));
      ExpectSameCloud(c, ParsePly(EncodePly(mesh, e), "rt.ply").vertices);
    }
  }
}

TEST(PlyReal, PcdCloudsSurviveAPlyTrip) {
  // A labelled, coloured Kinect frame through PLY: points, colour and labels unchanged.
  FACET_REQUIRE_SHARED(path, "pcl-mOSD-kinect-objects/segmentation/mOSD/test/test1.pcd");
  PointCloud c = ReadPcd(path);
  const TriangleMesh back = ParsePly(EncodePly(TriangleMesh{c, {}, {}, {}}), "kinect.ply");
  c.width = static_cast<std::uint32_t>(c.size());  // PLY has no rows
  c.height = 1;
  ExpectSameCloud(c, back.vertices);
}

}  // namespace
}  // namespace facet::io
