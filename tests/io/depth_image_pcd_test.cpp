// Depth TIFF back-projection against the organized PCD that PCL produced from the same frame.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/io/atomic_file.hpp"
#include "facet/io/depth_image.hpp"
#include "facet/io/pcd.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

/// Distance in units in the last place between two floats of the same sign.
std::int64_t UlpDistance(float a, float b) {
  std::int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  if ((ia < 0) != (ib < 0))
    return a == b ? 0 : std::abs(static_cast<std::int64_t>(ia & 0x7fffffff)) + (ib & 0x7fffffff);
  return std::abs(static_cast<std::int64_t>(ia) - ib);
}

TEST(DepthImagePcd, PclTiffBackProjectionReproducesThePcd) {
  const char* stamps[] = {"frame_20121214T142255.814212", "frame_20121214T142256.332395"};
  for (const char* stamp : stamps) {
    const std::string dir = "pcl-organized-frames/test/grabber_sequences/";
    FACET_REQUIRE_SHARED(tiff, dir + "tiff/" + stamp + "_depth.tiff");
    FACET_REQUIRE_SHARED(pcd, dir + "pcd/" + stamp + ".pcd");
    DepthImageMeta meta;  // pclzf/frame_…814212.xml: focal 525, principal point (320, 240), z factor 0.001
    meta.intrinsics.fx = meta.intrinsics.fy = 525.0;
    meta.intrinsics.cx = 320.0;
    meta.intrinsics.cy = 240.0;
    meta.depth_scale_m = 0.001;
    const PointCloud mine = ReadDepthImage(tiff, meta);
    const PointCloud theirs = ReadPcd(pcd);
    ASSERT_EQ(mine.width, theirs.width);
    ASSERT_EQ(mine.height, theirs.height);
    std::int64_t worst_ulp = 0;
    std::size_t valid = 0;
    for (std::size_t i = 0; i < mine.size(); ++i) {
      ASSERT_EQ(mine.IsValid(i), theirs.IsValid(i)) << stamp << " pixel " << i;
      if (!mine.IsValid(i)) continue;
      ++valid;
      for (int k = 0; k < 3; ++k) {
        // PCL computes in float; ours in double then rounds: a few ulp apart at most.
        const std::int64_t d = UlpDistance(mine.points[i][k], theirs.points[i][k]);
        worst_ulp = std::max(worst_ulp, std::abs(mine.points[i][k]) < 1e-6f ? 0 : d);
        ASSERT_LE(std::abs(mine.points[i][k] - theirs.points[i][k]),
                  1e-6f * std::max(1.0f, std::abs(theirs.points[i][k])))
            << stamp << " pixel " << i << " axis " << k;
      }
    }
    EXPECT_GT(valid, 271000u);
    EXPECT_LE(worst_ulp, 4) << stamp;
    RecordProperty(std::string("worst_ulp_") + stamp, std::to_string(worst_ulp));
  }
}

}  // namespace
}  // namespace facet::io
