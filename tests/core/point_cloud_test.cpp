#include "facet/core/point_cloud.hpp"

#include <gtest/gtest.h>

namespace facet {
namespace {

TEST(PointCloud, OrganizedStartsInvalidAndIndexesRowMajor) {
  PointCloud c = PointCloud::Organized(4, 3);
  EXPECT_TRUE(c.organized());
  EXPECT_EQ(c.size(), 12u);
  EXPECT_EQ(c.CountValid(), 0u);
  EXPECT_TRUE(c.Bounds().empty());
  c.points[c.Index(2, 1)] = {1, 2, 3};
  EXPECT_EQ(c.Index(2, 1), 6u);
  EXPECT_EQ(c.At(2, 1).z(), 3.0f);
  EXPECT_EQ(c.CountValid(), 1u);
  EXPECT_EQ(c.Bounds().max.z(), 3.0);
}

TEST(PointCloud, CheckConsistentNamesTheBadField) {
  PointCloud c = PointCloud::Unorganized(5);
  c.labels.resize(4);
  try {
    c.CheckConsistent();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("labels"), std::string::npos);
  }
  c.labels.resize(5);
  c.AddExtra("plane_id", FieldType::kUInt32);
  EXPECT_NO_THROW(c.CheckConsistent());
  c.width = 3;
  EXPECT_THROW(c.CheckConsistent(), std::invalid_argument);
}

TEST(PointCloud, FieldNamesAndSelectKeepFields) {
  PointCloud c = PointCloud::Unorganized(3);
  c.intensity = {1, 2, 3};
  auto& f = c.AddExtra("class", FieldType::kUInt8, 2);
  f.values = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(c.FieldNames(), (std::vector<std::string>{"x", "y", "z", "intensity", "class"}));
  const PointCloud s = c.Select({2, 0});
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s.intensity, (std::vector<float>{3, 1}));
  EXPECT_EQ(s.FindExtra("class")->values, (std::vector<double>{5, 6, 1, 2}));
  EXPECT_NO_THROW(s.CheckConsistent());
}

}  // namespace
}  // namespace facet
