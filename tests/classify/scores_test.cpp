#include <gtest/gtest.h>

#include <limits>

#include "facet/classify/confusion.hpp"
#include "facet/classify/features.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/classify/voxel_votes.hpp"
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

TEST(FixedRadius, OneSearchAtTheLargestRadiusGivesEachRadiusItsOwnNeighbourhood) {
  PointCloud c;
  testing::AddPlane(c, 40, 0.03, 0.002, 4);
  testing::AddLine(c, 150, 0.01, 0.002, 5, Eigen::Vector3f(0.3f, 0.2f, 0.4f));
  testing::AddScatter(c, 800, 0.6, 6, Eigen::Vector3f(0.9f, 0.6f, 0.3f));
  testing::Finish(c);
  const search::KdTree tree(c);
  std::vector<std::size_t> queries;
  for (std::size_t i = 0; i < c.size(); i += 7) queries.push_back(i);
  FixedScaleConfig config;
  config.max_neighbors = 200;  // some large neighbourhoods are cut to their nearest 200
  const std::vector<double> radii{0.05, 0.4, 0.15};
  const auto multi = MultiRadiusScales(c, tree, queries, radii, config);
  ASSERT_EQ(multi.size(), radii.size());
  std::size_t cut = 0, too_few = 0;
  for (std::size_t s = 0; s < radii.size(); ++s) {
    config.radius_m = radii[s];
    const auto one = FixedRadiusScales(c, tree, queries, config);
    EXPECT_EQ(multi[s].converged, one.converged);
    EXPECT_EQ(multi[s].degenerate, one.degenerate);
    for (std::size_t q = 0; q < queries.size(); ++q) {
      const PointScale &a = multi[s].points[q], &b = one.points[q];
      ASSERT_EQ(a.status, b.status) << radii[s] << " " << q;
      ASSERT_EQ(a.k, b.k);
      EXPECT_LE(a.radius_m, static_cast<float>(radii[s]));
      EXPECT_NEAR((a.eigenvalues - b.eigenvalues).norm(), 0.0, 1e-12 + 1e-9 * b.eigenvalues.norm());
      cut += a.k == config.max_neighbors;
      too_few += a.status == ScaleStatus::kTooFewNeighbors;
    }
  }
  EXPECT_GT(cut, 0u);      // the test covers the cut ...
  EXPECT_GT(too_few, 0u);  // ... and neighbourhoods too small at 5 cm
  EXPECT_THROW(MultiRadiusScales(c, tree, queries, {}, config), std::invalid_argument);
  EXPECT_THROW(MultiRadiusScales(c, tree, queries, {0.1, 0.0}, config), std::invalid_argument);
  EXPECT_THROW(MultiRadiusScales(c, tree, {c.size()}, {0.1}, config), std::invalid_argument);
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

// Seed 002 §4's voxel scores: one vote per cube, majority classes, ties to the lower id.
TEST(VoxelVotes, OneEntryPerVoxelWithItsMajorities) {
  PointCloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // voxel (0,0,0): truth 2,2,1 -> 2; predicted 3,2,3 -> 3. voxel (-1,0,0): truth 1,3 (tie -> 1),
  // predicted 0,1 (tie -> 0). (1,0,0): only an unevaluated point -> no voxel. Then a NaN point.
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(0.01f, 0.02f, 0.03f), Eigen::Vector3f(0.09f, 0.09f, 0.09f),
                                  Eigen::Vector3f(0.05f, 0.0f, 0.0f), Eigen::Vector3f(-0.05f, 0.0f, 0.0f),
                                  Eigen::Vector3f(-0.01f, 0.05f, 0.05f), Eigen::Vector3f(0.15f, 0.0f, 0.0f),
                                  Eigen::Vector3f(nan, nan, nan)})
    c.points.push_back(p);
  c.width = static_cast<std::uint32_t>(c.points.size());
  c.height = 1;
  const std::vector<std::uint32_t> truth{2, 2, 1, 1, 3, 0, 2}, predicted{3, 2, 3, 0, 1, 2, 2};
  const VoxelVotes v = VoteInVoxels(c, predicted, truth, 0.1);
  ASSERT_EQ(v.truth.size(), 2u);
  EXPECT_EQ(v.truth, (std::vector<std::uint32_t>{1, 2}));      // key order: (-1,0,0) then (0,0,0)
  EXPECT_EQ(v.predicted, (std::vector<std::uint32_t>{0, 3}));
  EXPECT_EQ(v.skipped_points, 1u);                               // the NaN point with a true class
  const ClassificationScores s = ScoreClassification(v.predicted, v.truth);
  EXPECT_EQ(s.evaluated, 2u);
  EXPECT_DOUBLE_EQ(s.accuracy, 0.0);
  EXPECT_THROW(VoteInVoxels(c, predicted, truth, 0.0), std::invalid_argument);
  EXPECT_THROW(VoteInVoxels(c, predicted, truth, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(VoteInVoxels(c, {1, 2}, truth, 0.1), std::invalid_argument);
  // A huge coordinate is skipped, not wrapped into another voxel.
  c.points[5] = Eigen::Vector3f(1e30f, 0, 0);
  std::vector<std::uint32_t> t2 = truth;
  t2[5] = 1;
  EXPECT_EQ(VoteInVoxels(c, predicted, t2, 0.1).skipped_points, 2u);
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
