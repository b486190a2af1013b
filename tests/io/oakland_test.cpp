#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <sstream>

#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"
#include "support/format_error.hpp"
#include "support/test_data.hpp"

namespace facet::io {
namespace {

using facet::testing::ExpectFormatError;

/// The label histogram of a `.stats` file: lines `  ID -- name -- COUNT`.
std::map<std::uint32_t, std::size_t> ReadStats(const std::filesystem::path& path) {
  std::map<std::uint32_t, std::size_t> counts;
  std::istringstream in(ReadWholeFile(path));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::uint32_t id = 0;
    std::string dash1, name, dash2;
    std::size_t count = 0;
    if (l >> id >> dash1 >> name >> dash2 >> count && dash1 == "--" && count > 0) counts[id] = count;
  }
  return counts;
}

TEST(Oakland, RealFileMatchesProvenanceAndStats) {
  FACET_REQUIRE_SHARED(path, "oakland-3d-cvpr09/Data/cmu_oakland_data/oakland_part2_ah.xyz_label_conf");
  FACET_REQUIRE_SHARED(stats, "oakland-3d-cvpr09/Data/cmu_oakland_data/stats/oakland_part2_ah.stats");
  const auto t0 = std::chrono::steady_clock::now();
  const PointCloud c = ReadOakland(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("parse_seconds", std::to_string(seconds));
  ASSERT_EQ(c.size(), 99998u);
  EXPECT_NO_THROW(c.CheckConsistent());
  const BoundingBox b = c.Bounds();  // [-462.3,-367.3] / [-118.2,-62.6] / [-13.8,9.3]
  EXPECT_NEAR(b.min.x(), -462.3, 0.06);
  EXPECT_NEAR(b.max.x(), -367.3, 0.06);
  EXPECT_NEAR(b.min.y(), -118.2, 0.06);
  EXPECT_NEAR(b.max.y(), -62.6, 0.06);
  EXPECT_NEAR(b.min.z(), -13.8, 0.06);
  EXPECT_NEAR(b.max.z(), 9.3, 0.06);
  const ExtraField* conf = c.FindExtra("confidence");
  ASSERT_NE(conf, nullptr);
  EXPECT_EQ(conf->type, FieldType::kInt32);
  for (double v : conf->values) ASSERT_EQ(v, 2.0);  // ground truth on every point
  std::map<std::uint32_t, std::size_t> histogram;
  for (std::uint32_t l : c.labels) ++histogram[l];
  EXPECT_EQ(histogram, ReadStats(stats));
}

TEST(Oakland, ParsesCommentsAndColumns) {
  const PointCloud c = ParseOakland(
      "#File format: x y z label_id confidence\n#  1000 -- to_label\n1.5 2 3 1203 2\n\n-4 5 6e1 1001 -1\n",
      "mem.xyz_label_conf");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(-4, 5, 60));
  EXPECT_EQ(c.labels, (std::vector<std::uint32_t>{1203, 1001}));
  EXPECT_EQ(c.FindExtra("confidence")->values, (std::vector<double>{2, -1}));
  EXPECT_TRUE(ParseOakland("# only a header\n", "h").empty());
}

TEST(Oakland, BadLinesNameFileAndLine) {
  ExpectFormatError([] { ParseOakland("1 2 3 4 5\n1 2 3 4\n", "bad.conf"); }, "bad.conf", ":2:");
  ExpectFormatError([] { ParseOakland("1 2 3 4 5 6\n", "bad.conf"); }, "bad.conf", ":1:");
  ExpectFormatError([] { ParseOakland("#\n1 2 3 1.5 2\n", "bad.conf"); }, "bad.conf", ":2: label");
  ExpectFormatError([] { ParseOakland("1 2 3 -7 2\n", "bad.conf"); }, "bad.conf", "out of range");
  ExpectFormatError([] { ParseOakland("1 2 3 4 99999999999\n", "bad.conf"); }, "bad.conf", "confidence");
  ExpectFormatError([] { ParseOakland("1 x 3 4 2\n", "bad.conf"); }, "bad.conf", "'x'");
}

}  // namespace
}  // namespace facet::io
