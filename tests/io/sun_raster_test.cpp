#include <gtest/gtest.h>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/segcomp_raster.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

SunRaster Sample(std::uint32_t w, std::uint32_t h, std::uint32_t depth) {
  SunRaster r;
  r.width = w;
  r.height = h;
  r.depth = depth;
  for (std::uint32_t i = 0; i < w * h; ++i) r.pixels.push_back((i * 37u) % (depth == 8 ? 256u : 65536u));
  return r;
}

TEST(SunRaster, RoundTripOddWidthsPadRows) {
  for (std::uint32_t depth : {8u, 16u})
    for (std::uint32_t w : {1u, 3u, 512u}) {
      const SunRaster r = Sample(w, 5, depth);
      const SunRaster back = ParseSunRaster(EncodeSunRaster(r), "mem.ras");
      EXPECT_EQ(back.width, w);
      EXPECT_EQ(back.depth, depth);
      EXPECT_EQ(back.pixels, r.pixels);
    }
}

TEST(SunRaster, DecodesByteEncodedRle) {
  // 4x2 8-bit image, rows padded to 4 bytes: [5 5 5 5][0x80 7 7 7] encoded with runs and an escape.
  std::string bytes = EncodeSunRaster(Sample(4, 2, 8)).substr(0, 32);
  bytes[23] = 2;  // type = byte-encoded
  const std::string payload = {'\x80', '\x03', '\x05', '\x80', '\x00', '\x80', '\x02', '\x07'};
  bytes += payload;
  const SunRaster r = ParseSunRaster(bytes, "rle.ras");
  EXPECT_EQ(r.pixels, (std::vector<std::uint32_t>{5, 5, 5, 5, 0x80, 7, 7, 7}));
}

TEST(SunRaster, BadInputNamesFileAndOffset) {
  const std::string good = EncodeSunRaster(Sample(8, 8, 8));
  auto expect_error = [](const std::string& bytes, const std::string& needle) {
    try {
      ParseSunRaster(bytes, "bad.gt-seg");
      FAIL() << "no error for " << needle;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.gt-seg"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(good.substr(0, 20), "header");
  expect_error("XXXX" + good.substr(4), "magic");
  expect_error(good.substr(0, good.size() - 3), "truncated");
  std::string huge = good;
  huge[4] = '\x7f';  // width 2^31-ish
  expect_error(huge, "absurd");
  std::string depth = good;
  depth[15] = 24;
  expect_error(depth, "depth");
  std::string rle = good.substr(0, 32);
  rle[23] = 2;
  expect_error(rle + std::string("\x80\x05", 2), "RLE");
}

TEST(SegCompImage, GtSegBecomesLabelsAndRangeBecomesDepth) {
  const auto dir = facet::testing::ScratchDir();
  SunRaster seg = Sample(6, 4, 8);
  seg.pixels[0] = 0;
  WriteSunRaster(dir / "img.gt-seg", seg);
  const PointCloud labels = ReadSegCompImage(dir / "img.gt-seg");
  ASSERT_TRUE(labels.organized());
  EXPECT_EQ(labels.labels, seg.pixels);
  SunRaster range = Sample(6, 4, 16);
  range.pixels[3] = 0;
  WriteSunRaster(dir / "img.range", range);
  const PointCloud depth = ReadSegCompImage(dir / "img.range");
  EXPECT_FALSE(depth.IsValid(3));
  EXPECT_EQ(depth.At(1, 1).z(), static_cast<float>(range.pixels[7]));
}

}  // namespace
}  // namespace facet::io
