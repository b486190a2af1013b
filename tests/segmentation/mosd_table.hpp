#pragma once
// The mOSD check shared by the segmentation tests (pcl-mOSD-kinect-objects: labels 1..9 are the
// table, label / 10 = k >= 1 is object k): the table is one plane with >= 80 % overlap both ways,
// and no object is merged into it (at most 25 % of an object's points on the table's plane).
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <tuple>
#include <utility>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/segmentation_result.hpp"

namespace facet::test {

inline void ExpectTableFoundAndObjectsKeptApart(const PointCloud& cloud, const SegmentationResult& r) {
  ASSERT_EQ(cloud.labels.size(), cloud.size());
  ASSERT_EQ(r.labels.size(), cloud.size());
  std::map<std::uint32_t, std::size_t> on_table, plane_size, object, object_on_table;
  std::size_t table = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (r.labels[i] != 0) ++plane_size[r.labels[i]];
    if (cloud.labels[i] >= 1 && cloud.labels[i] <= 9) {
      ++table;
      if (r.labels[i] != 0) ++on_table[r.labels[i]];
    }
  }
  ASSERT_GT(table, 0u);
  std::uint32_t best = 0;
  std::size_t overlap = 0;
  for (const auto& [id, n] : on_table)
    if (n > overlap) std::tie(best, overlap) = std::pair{id, n};
  ASSERT_NE(best, 0u) << "no plane on the table";
  EXPECT_GE(static_cast<double>(overlap) / static_cast<double>(table), 0.8) << "table recall";
  EXPECT_GE(static_cast<double>(overlap) / static_cast<double>(plane_size[best]), 0.8) << "table precision";
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.labels[i] < 10) continue;
    ++object[cloud.labels[i] / 10];
    if (r.labels[i] == best) ++object_on_table[cloud.labels[i] / 10];
  }
  for (const auto& [k, n] : object)
    EXPECT_LE(static_cast<double>(object_on_table[k]) / static_cast<double>(n), 0.25) << "object " << k << " merged";
}

}  // namespace facet::test
