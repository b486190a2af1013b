// Real indoor scans (../shared/data/3dtk-kurt3d-scans): labelled and refined.
#include <gtest/gtest.h>

#include <map>

#include "facet/io/threedtk.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "facet/semantic/scene.hpp"
#include "support/test_data.hpp"

namespace facet::semantic {
namespace {

TEST(Kurt3d, LabelledAndRefined) {
  FACET_REQUIRE_SHARED(file, "3dtk-kurt3d-scans/dat/scan000.3d");
  const PointCloud cloud = io::Read3dtkScan(file);
  const SegmentationResult seg = GrowRegionsOrganized(cloud, {});
  const ObservedScene scene = ObserveScene(cloud, seg, {});
  const Knowledge& k = DefaultKnowledge();
  const LabellingResult labels = LabelPlanes(k, scene.planes);
  ASSERT_FALSE(labels.labellings.empty()) << ToString(labels.status);
  std::map<std::string, std::vector<std::size_t>> by_label;
  for (std::size_t i = 0; i < scene.planes.size(); ++i) by_label[k.LabelName(labels.labellings[0].labels[i])].push_back(i);
  ASSERT_GE(by_label["floor"].size(), 1u);
  ASSERT_GE(by_label["ceiling"].size(), 1u);
  EXPECT_GE(by_label["wall"].size(), 2u);
  // The largest floor and ceiling planes are a room height apart (scanner-independent sanity).
  const auto height = [&](const char* label) {
    std::size_t best = by_label[label][0];
    for (const std::size_t i : by_label[label])
      if (scene.planes[i].points > scene.planes[best].points) best = i;
    return scene.planes[best].centroid.z();
  };
  const double room_height = height("ceiling") - height("floor");
  EXPECT_GT(room_height, 2.0);
  EXPECT_LT(room_height, 5.0);

  RefineConfig c;
  c.wildcard_id = k.WildcardId();
  std::map<Optimizer, RefineResult> results;
  for (const Optimizer o : {Optimizer::kPowell, Optimizer::kSimplex, Optimizer::kLevenbergMarquardt}) {
    c.optimizer = o;
    results[o] = RefineModel(ModelPlanes(scene, labels.labellings[0].labels), c);
    EXPECT_LT(results[o].energy_after, results[o].energy_before) << ToString(o);
  }
  const RefineResult& lm = results[Optimizer::kLevenbergMarquardt];
  EXPECT_EQ(lm.status, RefineStatus::kOk);
  EXPECT_LT(lm.max_violation_after_deg, 0.1);
  for (const auto& [o, r] : results) EXPECT_LE(lm.energy_after, r.energy_after * (1 + 1e-9)) << ToString(o);
}

// The scanner stands a few degrees off gravity; with the up axis levelled on the data the largest
// horizontal plane below the scanner is the floor in every scan (unlevelled, scan002's tilted
// floor compared its centroid height with small patches and was dropped as nofeature).
TEST(Kurt3d, LevelledUpKeepsTheLargestFloor) {
  for (const char* name : {"scan000", "scan001", "scan002"}) {
    FACET_REQUIRE_SHARED(file, std::string("3dtk-kurt3d-scans/dat/") + name + ".3d");
    const PointCloud cloud = io::Read3dtkScan(file);
    const SegmentationResult seg = GrowRegionsOrganized(cloud, {});
    RelationConfig relations;
    ObservedScene scene = ObserveScene(cloud, seg, relations);
    relations.up = LevelledUp(scene.planes, relations);
    RemeasureExtents(scene, relations);
    EXPECT_NEAR(relations.up.norm(), 1.0, 1e-9);
    EXPECT_GT(relations.up.z(), std::cos(relations.orientation_tol_deg * 3.14159265358979 / 180.0)) << name;
    const LabellingResult labels = LabelPlanes(DefaultKnowledge(), scene.planes, relations);
    ASSERT_FALSE(labels.labellings.empty()) << name;
    std::size_t largest = scene.planes.size();
    for (std::size_t i = 0; i < scene.planes.size(); ++i)
      if (Orientation(scene.planes[i].plane, relations) == Relation::kHorizontal && scene.planes[i].centroid.dot(relations.up) < 0 &&
          (largest == scene.planes.size() || scene.planes[i].points > scene.planes[largest].points))
        largest = i;
    ASSERT_LT(largest, scene.planes.size()) << name;
    EXPECT_EQ(DefaultKnowledge().LabelName(labels.labellings[0].labels[largest]), "floor") << name;
  }
}

}  // namespace
}  // namespace facet::semantic
