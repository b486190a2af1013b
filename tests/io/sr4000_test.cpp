#include <gtest/gtest.h>

#include <cmath>

#include "facet/core/error.hpp"
#include "facet/io/text_formats.hpp"
#include "support/format_error.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using facet::testing::ExpectFormatError;

TEST(Sr4000, RealFrameMatchesProvenance) {
  FACET_REQUIRE_SHARED(path, "sr4000-tof-frames/VRO/Translation/Y1/frm_0001.dat");
  const Sr4000Frame f = ReadSr4000Frame(path);
  const PointCloud& c = f.cloud;
  ASSERT_EQ(c.width, 176u);
  ASSERT_EQ(c.height, 144u);
  EXPECT_NO_THROW(c.CheckConsistent());
  EXPECT_EQ(f.timestamp_ms, 0.0);
  // Pixel (0, 0): distance 1.9052, xVector 0.8730, yVector 0.7133, amplitude 828, confidence 5.
  EXPECT_EQ(c.At(0, 0), Eigen::Vector3f(0.8730f, 0.7133f, 1.9052f));
  EXPECT_EQ(c.intensity[0], 828.0f);
  const ExtraField* conf = c.FindExtra("confidence");
  ASSERT_NE(conf, nullptr);
  EXPECT_EQ(conf->values[0], 5.0);
  EXPECT_EQ(c.At(1, 0), Eigen::Vector3f(0.8488f, 0.7016f, 1.8840f));
  const BoundingBox b = c.Bounds();  // observed: x -1.70 … 1.20, y -0.42 … 1.53, distance 0.0023 … 4.91
  EXPECT_GE(b.min.x(), -1.71);
  EXPECT_LE(b.max.x(), 1.21);
  EXPECT_GE(b.min.y(), -0.43);
  EXPECT_LE(b.max.y(), 1.54);
  EXPECT_GT(b.min.z(), 0.0);
  EXPECT_LE(b.max.z(), 4.92);
  EXPECT_GT(c.CountValid(), c.size() * 9 / 10);
  for (double v : conf->values) ASSERT_TRUE(v >= 0 && v <= 7) << v;
  for (float a : c.intensity) ASSERT_TRUE(a >= 0 && a <= 3286) << a;
}

TEST(Sr4000, TimeStampsWithinAGroup) {
  FACET_REQUIRE_SHARED(path, "sr4000-tof-frames/VRO/Translation/Y1/frm_0002.dat");
  const double t = ReadSr4000Frame(path).timestamp_ms;
  EXPECT_TRUE(t == 31.0 || t == 32.0) << t;
}

/// A W×H export with the given values per section (distance, x, y, amplitude, confidence).
std::string Synthetic(int w, int h, double distance = 1.0) {
  const char* headers[] = {"% Calibrated Distance", "% Calibrated xVector", "% Calibrated yVector",
                           "% Amplitude", "% Confidence map"};
  std::string s;
  for (int k = 0; k < 5; ++k) {
    s += headers[k];
    s += '\n';
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const double v = k == 0   ? (r == 0 && c == 1 ? 0.0 : distance)
                         : k == 1 ? 0.1 * c
                         : k == 2 ? 0.2 * r
                         : k == 3 ? 100 + c
                                  : 3;
        if (c) s += '\t';
        s += std::to_string(v);
      }
      s += "\n";
    }
  }
  s += "% additional data / time stamp [ms]\n125\tnan\tnan\n";
  return s;
}

TEST(Sr4000, SyntheticFrameAnySize) {
  const Sr4000Frame f = ParseSr4000Frame(Synthetic(3, 2), "syn.dat");
  const PointCloud& c = f.cloud;
  ASSERT_EQ(c.width, 3u);
  ASSERT_EQ(c.height, 2u);
  EXPECT_EQ(f.timestamp_ms, 125.0);
  EXPECT_FALSE(c.IsValid(c.Index(1, 0)));  // distance 0 = invalid
  EXPECT_EQ(c.intensity[c.Index(1, 0)], 101.0f);
  EXPECT_EQ(c.At(2, 1), Eigen::Vector3f(0.2f, 0.2f, 1.0f));
  EXPECT_EQ(c.CountValid(), 5u);
  EXPECT_EQ(ParseSr4000(Synthetic(3, 2, std::nan("")), "nan.dat").CountValid(), 0u);
}

TEST(Sr4000, BadExportsNameFileAndLine) {
  const std::string good = Synthetic(3, 2);
  // Row 2 of the distance section (line 3) one value short.
  const std::size_t line3 = good.find('\n', good.find('\n') + 1) + 1;
  const std::string short_row = good.substr(0, line3) + "1\t1\n" + good.substr(good.find('\n', line3) + 1);
  ExpectFormatError([&] { ParseSr4000(short_row, "row.dat"); }, "row.dat", ":3:");
  // A section missing.
  std::string missing = good.substr(0, good.find("% Amplitude")) + good.substr(good.find("% Confidence map"));
  ExpectFormatError([&] { ParseSr4000(missing, "missing.dat"); }, "missing.dat", "Amplitude");
  // One row fewer in the xVector section.
  const std::size_t xs = good.find("% Calibrated xVector");
  const std::size_t xrow = good.find('\n', xs) + 1;
  std::string fewer = good.substr(0, xrow) + good.substr(good.find('\n', xrow) + 1);
  ExpectFormatError([&] { ParseSr4000(fewer, "fewer.dat"); }, "fewer.dat", "has 1 rows, expected 2");
  // One row more.
  std::string more = good.substr(0, xrow) + "1\t2\t3\n" + good.substr(xrow);
  ExpectFormatError([&] { ParseSr4000(more, "more.dat"); }, "more.dat", "more than 2 rows");
  ExpectFormatError([] { ParseSr4000("1 2 3\n", "head.dat"); }, "head.dat", ":1:");
  ExpectFormatError([&] { ParseSr4000(good + "% Amplitude\n", "twice.dat"); }, "twice.dat", "twice");
  ExpectFormatError([] { ParseSr4000("% Something else\n", "unk.dat"); }, "unk.dat", "unknown section");
  std::string junk = good;
  junk.replace(junk.find("100.000000"), 10, "1x0");
  ExpectFormatError([&] { ParseSr4000(junk, "junk.dat"); }, "junk.dat", "1x0");
  ExpectFormatError([] { ParseSr4000("", "empty.dat"); }, "empty.dat", "missing section");
}

}  // namespace
}  // namespace facet::io
