// Real data: Oakland 3-D (CMU). Train on a subsample of one file, test on a subsample of another
// (disjoint parts of the campus, see PROVENANCE.md); the full evaluation is in docs/classification.md.
#include <gtest/gtest.h>

#include "facet/classify/classifier.hpp"
#include "facet/classify/confusion.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/io/text_formats.hpp"
#include "support/test_data.hpp"

namespace facet::classify {
namespace {

constexpr const char* kDir = "oakland-3d-cvpr09/Data/cmu_oakland_data/";

TEST(OaklandReal, AdaptiveScaleTrainedOnOneFileClassifiesAnother) {
  FACET_REQUIRE_SHARED(train_path, std::string(kDir) + "oakland_part2_ac.xyz_label_conf");
  FACET_REQUIRE_SHARED(test_path, std::string(kDir) + "oakland_part2_aj.xyz_label_conf");
  const LabelMap map =
      ReadLabelMap(std::filesystem::path(FACET_SOURCE_DIR) / "config/label-maps/oakland-3class.txt");
  const PointCloud train_cloud = io::ReadOakland(train_path);
  const PointCloud test_cloud = io::ReadOakland(test_path);
  const LabelledCloud train{&train_cloud, MapLabels(train_cloud.labels, map)};
  const std::vector<std::uint32_t> truth_all = MapLabels(test_cloud.labels, map);
  std::vector<std::size_t> queries;  // every 25th labelled point: 4 000 queries
  std::vector<std::uint32_t> truth;
  for (std::size_t i = 0; i < truth_all.size(); i += 25)
    if (truth_all[i] != 0) {
      queries.push_back(i);
      truth.push_back(truth_all[i]);
    }
  TrainConfig config;
  config.spec.selection.assumed_range_m = 10.0;  // no sensor positions in these files
  config.max_queries_per_cloud = 2000;
  config.em.max_iterations = 50;
  const TrainResult t = TrainClassifier({train}, config);
  const ClassificationScores s =
      ScoreClassification(ClassifyCloud(test_cloud, t.model, queries).classes, truth);
  EXPECT_GE(s.accuracy, 0.85);
  EXPECT_GE(*s.classes[1].recall, 0.9);  // surface
  EXPECT_GE(*s.classes[0].recall, 0.6);  // vegetation
}

}  // namespace
}  // namespace facet::classify
