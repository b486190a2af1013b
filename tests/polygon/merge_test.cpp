#include <gtest/gtest.h>

#include "facet/polygon/merge.hpp"
#include "facet/polygon/outline.hpp"
#include "synthetic.hpp"

namespace facet::polygon {
namespace {

// One wall split by labels into pieces; each piece gets the same (or a tilted) plane.
struct Split {
  PointCloud cloud;
  std::vector<std::uint32_t> labels;
};

Split Pieces(const std::vector<std::vector<std::uint32_t>>& rows_of_labels, std::uint32_t cell) {
  const auto h = static_cast<std::uint32_t>(rows_of_labels.size()) * cell;
  const auto w = static_cast<std::uint32_t>(rows_of_labels[0].size()) * cell;
  Split s{testing::PlaneCloud(w, h, Plane{Eigen::Vector3d(0, 0, -1), 3.0}), {}};
  s.labels.resize(s.cloud.size());
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) s.labels[s.cloud.Index(u, v)] = rows_of_labels[v / cell][u / cell];
  return s;
}

TEST(MergeRegions, CoplanarNeighboursSharingOneSequenceMerge) {
  const Plane wall{Eigen::Vector3d(0, 0, -1), 3.0};
  // 1 | 2 side by side, 3 below both: all coplanar → one region, repeatedly merged.
  const Split s = Pieces({{1, 2}, {3, 3}}, 10);
  const RegionMergeResult r = MergeCoplanarRegions(s.cloud, s.labels, {wall, wall, wall});
  EXPECT_EQ(r.merges, 2u);
  ASSERT_EQ(r.planes.size(), 1u);
  for (const std::uint32_t l : r.labels) EXPECT_EQ(l, 1u);
  const OutlineResult o = ExtractOutlines(s.cloud, r.labels, r.planes);
  ASSERT_EQ(o.regions[0].polygons.size(), 1u);
  EXPECT_TRUE(o.regions[0].polygons[0].polygon.holes.empty());
}

TEST(MergeRegions, TwoSequencesOrTiltedPlanesDoNotMerge) {
  const Plane wall{Eigen::Vector3d(0, 0, -1), 3.0};
  // A U (label 1) closed by a bar (label 2) on top: two common sequences, as the merged
  // polygon would enclose the hole (label 0) in the middle.
  const Split u = Pieces({{2, 2, 2}, {1, 0, 1}, {1, 1, 1}}, 8);
  EXPECT_EQ(MergeCoplanarRegions(u.cloud, u.labels, {wall, wall}).merges, 0u);
  // Side by side but 10° apart.
  const Split t = Pieces({{1, 2}}, 12);
  const Plane tilted = Plane::FromPointNormal({0, 0, 3}, Eigen::Vector3d(std::sin(0.17), 0, -std::cos(0.17)));
  EXPECT_EQ(MergeCoplanarRegions(t.cloud, t.labels, {wall, tilted}).merges, 0u);
  // Parallel but 10 cm apart.
  EXPECT_EQ(MergeCoplanarRegions(t.cloud, t.labels, {wall, Plane{wall.normal, 3.1}}).merges, 0u);
  // Unorganized clouds are returned unchanged.
  PointCloud flat = t.cloud;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  const RegionMergeResult none = MergeCoplanarRegions(flat, t.labels, {wall, wall});
  EXPECT_EQ(none.merges, 0u);
  EXPECT_EQ(none.labels, t.labels);
  MergeConfig bad;
  bad.max_angle_deg = 0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  EXPECT_THROW(MergeCoplanarRegions(t.cloud, t.labels, {wall}), std::invalid_argument);
}

}  // namespace
}  // namespace facet::polygon
