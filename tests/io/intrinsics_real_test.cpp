// Pinhole intrinsics recovered from real organized PCD files (they carry none themselves).
#include <gtest/gtest.h>

#include "facet/core/intrinsics_estimation.hpp"
#include "facet/io/pcd.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

TEST(EstimatePinholeIntrinsicsReal, KinectFramesOfMosdAndPclGrabber) {
  for (const char* rel : {"pcl-mOSD-kinect-objects/segmentation/mOSD/test/test5.pcd",
                          "pcl-organized-frames/test/grabber_sequences/pcd/frame_20121214T142255.814212.pcd"}) {
    FACET_REQUIRE_SHARED(path, rel);
    const auto e = EstimatePinholeIntrinsics(ReadPcd(path));
    ASSERT_TRUE(e.has_value()) << rel;
    // PROVENANCE of the grabber frames: fx = fy = 525, principal point (320, 240) ± half a pixel.
    EXPECT_NEAR(e->intrinsics.fx, 525.0, 0.5) << rel;
    EXPECT_NEAR(e->intrinsics.fy, 525.0, 0.5) << rel;
    EXPECT_NEAR(e->intrinsics.cx, 320.0, 1.0) << rel;
    EXPECT_NEAR(e->intrinsics.cy, 240.0, 1.0) << rel;
  }
}

}  // namespace
}  // namespace facet::io
