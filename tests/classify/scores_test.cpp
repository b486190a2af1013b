#include <gtest/gtest.h>

#include "facet/classify/confusion.hpp"
#include "facet/classify/features.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/core/error.hpp"
#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

TEST(Saliency, Equation21AndItsSumNormalisation) {
  const Eigen::Vector3d l(1, 3, 10);
  EXPECT_EQ(SaliencyFeatures(l, FeatureNormalization::kRaw), Eigen::Vector3d(1, 2, 7));
  EXPECT_TRUE(SaliencyFeatures(l, FeatureNormalization::kSum).isApprox(Eigen::Vector3d(1, 2, 7) / 14.0));
  EXPECT_EQ(SaliencyFeatures(Eigen::Vector3d::Zero(), FeatureNormalization::kSum), Eigen::Vector3d::Zero());
}

TEST(FixedRadius, ShapesGiveTheirDominantSaliency) {
  PointCloud c;
  testing::AddPlane(c, 50, 0.02, 0.0, 1);                              // 0..2499
  testing::AddLine(c, 200, 0.01, 0.002, 2, Eigen::Vector3f(5, 0, 0));  // 2500..2699
  testing::AddScatter(c, 3000, 1.0, 3, Eigen::Vector3f(10, 0, 0));     // 2700..
  testing::Finish(c);
  const search::KdTree tree(c);
  FixedScaleConfig config;
  config.radius_m = 0.3;
  const auto r = FixedRadiusScales(c, tree, {25 * 50 + 25, 2600, 2700 + 1500}, config);
  int dominant[3];
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(HasEigenvalues(r.points[i].status)) << i;
    SaliencyFeatures(r.points[i].eigenvalues, FeatureNormalization::kSum).maxCoeff(&dominant[i]);
  }
  EXPECT_EQ(dominant[0], 1);  // surface-ness
  EXPECT_EQ(dominant[1], 2);  // curve-ness
  EXPECT_NEAR(r.points[0].radius_m, 0.3f, 0.03f);
  EXPECT_EQ(r.points[1].status, ScaleStatus::kConverged);
  // A scatter is the one whose point-ness is largest of the three.
  const auto point_ness = [&](int i) {
    return SaliencyFeatures(r.points[i].eigenvalues, FeatureNormalization::kSum)(0);
  };
  EXPECT_GT(point_ness(2), 5 * point_ness(0));
  EXPECT_GT(point_ness(2), 5 * point_ness(1));
  config.radius_m = -1;
  EXPECT_THROW(FixedRadiusScales(c, tree, {0}, config), std::invalid_argument);
}

TEST(ConfusionMatrix, CountsPrecisionRecallAccuracy) {
  //                 truth:  1  1  1  2  2  3  0  3
  const std::vector<std::uint32_t> truth{1, 1, 1, 2, 2, 3, 0, 3};
  const std::vector<std::uint32_t> pred{1, 1, 2, 2, 2, 0, 3, 1};
  const auto s = ScoreClassification(pred, truth);
  EXPECT_EQ(s.evaluated, 7u);
  EXPECT_EQ(s.ignored, 1u);
  EXPECT_EQ(s.unclassified, 1u);
  EXPECT_EQ(s.counts[1][2], 1u);
  EXPECT_EQ(s.counts[3][1], 1u);
  EXPECT_DOUBLE_EQ(s.accuracy, 4.0 / 7.0);
  EXPECT_DOUBLE_EQ(*s.classes[0].precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.classes[0].recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.classes[1].precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.classes[1].recall, 1.0);
  EXPECT_FALSE(s.classes[2].precision.has_value());
  EXPECT_DOUBLE_EQ(*s.classes[2].recall, 0.0);
  EXPECT_THROW(ScoreClassification({1}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(ScoreClassification({7}, {1}), std::invalid_argument);
}

TEST(LabelMap, ParsesAndRejectsBadLines) {
  const LabelMap m =
      ParseLabelMap("# comment\n1300 vegetation\n1203 surface  # road\n\n1103 linear\n", "m.txt");
  EXPECT_EQ(m(1300), 1u);
  EXPECT_EQ(m(1203), 2u);
  EXPECT_EQ(m(1103), 3u);
  EXPECT_EQ(m(1501), 0u);
  auto error_of = [](const std::string& text) {
    try {
      ParseLabelMap(text, "m.txt");
    } catch (const FormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("1300 vegetation\n12x surface\n"), "m.txt:2: source id is not a valid number: '12x'");
  EXPECT_EQ(error_of("1300 trees\n"),
            "m.txt:1: unknown class 'trees' (expected vegetation, surface or linear)");
  EXPECT_EQ(error_of("1 surface\n1 linear\n"), "m.txt:2: source id 1 is listed twice");
  EXPECT_EQ(error_of("1 surface extra\n"), "m.txt:1: expected 'source_id class_name', found 3 columns");
  EXPECT_EQ(error_of("# nothing\n"), "m.txt: label map lists no id");
}

}  // namespace
}  // namespace facet::classify
