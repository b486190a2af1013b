#include "facet/io/depth_image.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "support/format_error.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using facet::testing::ExpectFormatError;

DepthImageMeta CapeIrMeta() {
  DepthImageMeta m;  // PROVENANCE: IR_intrinsic_params of calib_params.xml, depth in mm
  m.intrinsics.fx = 575.927;
  m.intrinsics.fy = 576.408;
  m.intrinsics.cx = 315.150;
  m.intrinsics.cy = 230.586;
  m.depth_scale_m = 0.001;
  return m;
}

TEST(DepthImage, CapePngDecodesAndBackProjects) {
  FACET_REQUIRE_SHARED(path, "cape-rgbd-example-frame/Data/seq_example/depth_0.png");
  const Raster16 r = DecodePng16(ReadWholeFile(path), path.string());
  ASSERT_EQ(r.width, 640u);
  ASSERT_EQ(r.height, 480u);
  std::size_t nonzero = 0;
  std::uint16_t lo = 65535, hi = 0;
  for (std::uint16_t d : r.pixels)
    if (d != 0) {
      ++nonzero;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  EXPECT_EQ(nonzero, 261944u);
  EXPECT_EQ(lo, 832);
  EXPECT_EQ(hi, 6990);

  const PointCloud c = ReadDepthImage(path, CapeIrMeta());
  ASSERT_EQ(c.width, 640u);
  ASSERT_EQ(c.height, 480u);
  ASSERT_TRUE(c.intrinsics.has_value());
  EXPECT_EQ(c.intrinsics->width, 640u);
  EXPECT_EQ(c.CountValid(), 261944u);
  const BoundingBox b = c.Bounds();
  EXPECT_NEAR(b.min.z(), 0.832, 1e-6);
  EXPECT_NEAR(b.max.z(), 6.990, 1e-6);
  // Each valid point projects back onto its own pixel.
  for (std::size_t i = 0; i < c.size(); i += 997) {
    if (!c.IsValid(i)) continue;
    const auto px = c.intrinsics->Project(c.points[i].cast<double>());
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), static_cast<double>(i % 640), 1e-3);
    EXPECT_NEAR(px->y(), static_cast<double>(i / 640), 1e-3);
    EXPECT_NEAR(c.points[i].z(), r.pixels[i] * 0.001, 1e-6);
  }
}

TEST(DepthImage, PclTiffsHaveTheProvenanceCounts) {
  const std::pair<const char*, std::size_t> frames[] = {{"frame_20121214T142255.814212", 271575},
                                                        {"frame_20121214T142256.068683", 271395},
                                                        {"frame_20121214T142256.332395", 271328}};
  for (const auto& [stamp, count] : frames) {
    FACET_REQUIRE_SHARED(
        path, std::string("pcl-organized-frames/test/grabber_sequences/tiff/") + stamp + "_depth.tiff");
    const Raster16 r = DecodeTiff16(ReadWholeFile(path), path.string());
    ASSERT_EQ(r.width, 640u);
    ASSERT_EQ(r.height, 480u);
    const std::size_t nonzero =
        r.pixels.size() - static_cast<std::size_t>(std::count(r.pixels.begin(), r.pixels.end(), 0));
    EXPECT_EQ(nonzero, count) << stamp;
    std::uint16_t lo = 65535, hi = 0;
    for (std::uint16_t d : r.pixels)
      if (d != 0) lo = std::min(lo, d), hi = std::max(hi, d);
    EXPECT_GE(lo, 666);
    EXPECT_LE(hi, 1731);
  }
}

Raster16 Ramp(std::uint32_t w, std::uint32_t h) {
  Raster16 r;
  r.width = w;
  r.height = h;
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u)
      r.pixels.push_back(
          static_cast<std::uint16_t>((u * 977 + v * 131 + (u == v ? 0 : 500)) % 65536 * ((u + v) % 7 != 0)));
  return r;
}

TEST(DepthImage, EncodersRoundTripEveryValue) {
  Raster16 r = Ramp(67, 41);
  r.pixels[5] = 65535;
  for (int tiff = 0; tiff < 2; ++tiff) {
    const std::string bytes = tiff ? EncodeTiff16(r) : EncodePng16(r);
    const Raster16 back = DecodeDepthRaster(bytes, "mem");
    EXPECT_EQ(back.width, r.width);
    EXPECT_EQ(back.height, r.height);
    EXPECT_EQ(back.pixels, r.pixels) << (tiff ? "tiff" : "png");
  }
  Raster16 wrong = r;
  wrong.pixels.pop_back();
  EXPECT_THROW(EncodePng16(wrong), std::invalid_argument);
  EXPECT_THROW(EncodeTiff16(wrong), std::invalid_argument);
}

TEST(DepthImage, WriteReadWithSidecarRoundTrips) {
  DepthImageMeta meta;
  meta.intrinsics.fx = 300;
  meta.intrinsics.fy = 310;
  meta.intrinsics.cx = 33.5;
  meta.intrinsics.cy = 20;
  meta.intrinsics.k1 = 0.01;
  meta.depth_scale_m = 0.0005;
  const PointCloud cloud = DepthRasterToCloud(Ramp(67, 41), meta, "ramp");
  const auto dir = facet::testing::ScratchDir();
  for (const char* file : {"d.png", "d.tiff"}) {
    WriteDepthImage(dir / file, cloud, meta.depth_scale_m);
    EXPECT_EQ(DepthSidecarPath(dir / file), dir / (std::string(file) + ".json"));
    const PointCloud back = ReadDepthImage(dir / file);
    ASSERT_EQ(back.size(), cloud.size());
    ASSERT_TRUE(back.intrinsics.has_value());
    EXPECT_EQ(back.intrinsics->fx, 300.0);
    EXPECT_EQ(back.intrinsics->k1, 0.01);
    EXPECT_EQ(back.CountValid(), cloud.CountValid());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.IsValid(i)) {
        EXPECT_FALSE(back.IsValid(i));
        continue;
      }
      ASSERT_EQ(back.points[i], cloud.points[i]) << file << " " << i;
    }
  }
}

TEST(DepthImage, RadialDepthIsRangeAlongTheRay) {
  DepthImageMeta meta;
  meta.intrinsics.fx = meta.intrinsics.fy = 100;
  meta.intrinsics.cx = meta.intrinsics.cy = 0;
  meta.radial = true;
  Raster16 r;
  r.width = 2;
  r.height = 2;
  r.pixels = {0, 2000, 0, 1000};
  const PointCloud c = DepthRasterToCloud(r, meta, "radial");
  EXPECT_NEAR(c.points[1].norm(), 2.0, 1e-6);
  EXPECT_NEAR(c.points[3].norm(), 1.0, 1e-6);
  EXPECT_LT(c.points[3].z(), 1.0f);
}

TEST(DepthImage, SidecarErrorsNameFileAndKey) {
  const auto dir = facet::testing::ScratchDir();
  auto write = [&](const std::string& name, const std::string& text) {
    WriteFileAtomically(dir / name, text);
    return dir / name;
  };
  const auto missing = write("missing.json", R"({"fx": 500, "fy": 500, "cx": 320})");
  ExpectFormatError([&] { ReadDepthSidecar(missing); }, missing.string(), "\"cy\"");
  const auto bad_json = write("bad.json", R"({"fx": 500,)");
  ExpectFormatError([&] { ReadDepthSidecar(bad_json); }, bad_json.string(), "JSON");
  const auto text_fx = write("text.json", R"({"fx": "500", "fy": 500, "cx": 320, "cy": 240})");
  ExpectFormatError([&] { ReadDepthSidecar(text_fx); }, text_fx.string(), "\"fx\"");
  const auto zero = write("zero.json", R"({"fx": 0, "fy": 500, "cx": 320, "cy": 240})");
  ExpectFormatError([&] { ReadDepthSidecar(zero); }, zero.string(), "\"fx\"");
  const auto scale = write("scale.json", R"({"fx": 5, "fy": 5, "cx": 3, "cy": 2, "depth_scale": -1})");
  ExpectFormatError([&] { ReadDepthSidecar(scale); }, scale.string(), "depth_scale");
  const auto type = write("type.json", R"({"fx": 5, "fy": 5, "cx": 3, "cy": 2, "depth_type": "disparity"})");
  ExpectFormatError([&] { ReadDepthSidecar(type); }, type.string(), "depth_type");
  const auto ok = write("ok.json", R"({"fx": 5, "fy": 6, "cx": 3, "cy": 2, "depth_type": "range"})");
  const DepthImageMeta m = ReadDepthSidecar(ok);
  EXPECT_TRUE(m.radial);
  EXPECT_EQ(m.depth_scale_m, 0.001);
  EXPECT_EQ(m.intrinsics.fy, 6.0);
  EXPECT_THROW(ReadDepthSidecar(dir / "absent.json"), IoError);
  // The sidecar's size must match the image.
  WriteFileAtomically(dir / "img.png", EncodePng16(Ramp(4, 3)));
  write("img.json", R"({"fx": 5, "fy": 5, "cx": 3, "cy": 2, "width": 5, "height": 3})");
  EXPECT_EQ(DepthSidecarPath(dir / "img.png"), dir / "img.json");
  ExpectFormatError([&] { ReadDepthImage(dir / "img.png"); }, (dir / "img.png").string(), "5x3");
}

/// Sets byte `at` of a PNG to `value` and fixes the CRC of the chunk holding it (IHDR here).
std::string PatchIhdr(std::string png, std::size_t at, std::uint8_t value) {
  png[at] = static_cast<char>(value);
  const std::uint32_t crc =
      static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(png.data() + 12), 17));
  for (int k = 0; k < 4; ++k) png[29 + k] = static_cast<char>((crc >> (24 - 8 * k)) & 0xff);
  return png;
}

/// Sets the SHORT value of `tag` in the first IFD of a little-endian TIFF.
std::string PatchTiffTag(std::string tiff, std::uint16_t tag, std::uint16_t value) {
  auto u32 = [&](std::size_t o) {
    std::uint32_t v;
    std::memcpy(&v, tiff.data() + o, 4);
    return v;
  };
  auto u16 = [&](std::size_t o) {
    std::uint16_t v;
    std::memcpy(&v, tiff.data() + o, 2);
    return v;
  };
  const std::size_t ifd = u32(4);
  for (std::size_t e = 0; e < u16(ifd); ++e) {
    const std::size_t entry = ifd + 2 + 12 * e;
    if (u16(entry) == tag) std::memcpy(tiff.data() + entry + 8, &value, 2);
  }
  return tiff;
}

TEST(DepthImage, BadImagesNameTheFile) {
  const std::string png = EncodePng16(Ramp(16, 8));
  ExpectFormatError([&] { DecodePng16(png.substr(0, png.size() / 2), "cut.png"); }, "cut.png", "PNG");
  ExpectFormatError([&] { DecodePng16(png.substr(0, 30), "head.png"); }, "head.png", "PNG");
  ExpectFormatError([&] { DecodePng16(PatchIhdr(png, 24, 8), "8bit.png"); }, "8bit.png", "16-bit");
  ExpectFormatError([&] { DecodePng16(PatchIhdr(png, 25, 2), "rgb.png"); }, "rgb.png", "16-bit");
  // A lying header: 60000 × 8 pixels from a few hundred bytes is refused before allocating.
  std::string huge = PatchIhdr(PatchIhdr(png, 18, 0xea), 19, 0x60);
  ExpectFormatError([&] { DecodePng16(huge, "huge.png"); }, "huge.png", "cannot be held");
  std::string corrupt = png;
  corrupt[png.size() / 2] = static_cast<char>(corrupt[png.size() / 2] ^ 0x55);
  ExpectFormatError([&] { DecodePng16(corrupt, "crc.png"); }, "crc.png", "PNG");

  const std::string tiff = EncodeTiff16(Ramp(16, 8));
  ExpectFormatError([&] { DecodeTiff16(tiff.substr(0, 12), "cut.tiff"); }, "cut.tiff", "TIFF");
  ExpectFormatError([&] { DecodeTiff16(PatchTiffTag(tiff, 258, 8), "8bit.tiff"); }, "8bit.tiff", "16-bit");
  ExpectFormatError([&] { DecodeTiff16(PatchTiffTag(tiff, 277, 3), "rgb.tiff"); }, "rgb.tiff", "TIFF");
  ExpectFormatError([&] { DecodeTiff16(PatchTiffTag(tiff, 339, 3), "float.tiff"); }, "float.tiff", "TIFF");
  ExpectFormatError([&] { DecodeTiff16(PatchTiffTag(tiff, 256, 60000), "huge.tiff"); }, "huge.tiff", "TIFF");
  ExpectFormatError([&] { DecodeDepthRaster("GIF89a....", "x.gif"); }, "x.gif", "byte 0");
  ExpectFormatError([&] { DecodeDepthRaster("", "empty"); }, "empty", "byte 0");
}

}  // namespace
}  // namespace facet::io
