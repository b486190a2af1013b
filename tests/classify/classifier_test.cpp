#include "facet/classify/classifier.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "facet/classify/confusion.hpp"
#include "facet/classify/label_map.hpp"
#include "facet/classify/model_io.hpp"
#include "facet/core/error.hpp"
#include "support/test_data.hpp"
#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

/// Ground (surface), wires (linear) and bushes (vegetation) with their classes; `seed` moves
/// the noise and the scatter.
LabelledCloud Scene(PointCloud& c, std::uint64_t seed) {
  LabelledCloud lc{&c, {}};
  testing::AddPlane(c, 70, 0.03, 0.003, seed);
  lc.classes.resize(c.points.size(), 2);
  for (std::uint64_t w = 0; w < 4; ++w)
    testing::AddLine(
        c, 300, 0.01, 0.003, seed + 10 + w,
        Eigen::Vector3f(0.0f, 0.4f * static_cast<float>(w), 1.0f + 0.3f * static_cast<float>(w)));
  lc.classes.resize(c.points.size(), 3);
  for (std::uint64_t b = 0; b < 3; ++b)
    testing::AddScatter(c, 1500, 0.5, seed + 20 + b, Eigen::Vector3f(3.0f + static_cast<float>(b), 0, 0.2f));
  lc.classes.resize(c.points.size(), 1);
  testing::Finish(c);
  return lc;
}

TrainConfig SmallTraining(ScaleMethod method) {
  TrainConfig t;
  t.spec.method = method;
  t.spec.selection.assumed_range_m = 5.0;
  t.spec.fixed.radius_m = 0.15;
  t.spec.multi_radii_m = {0.08, 0.15, 0.3};
  // OpenCV's EM costs about 3 µs per sample, component and iteration: few samples keep this quick.
  t.max_queries_per_cloud = 600;
  t.max_samples_per_class = 400;
  t.em.components = 3;
  t.em.max_iterations = 30;
  return t;
}

TEST(Classifier, SeparatesSurfacesWiresAndScatterOnAnotherSceneWithEveryScaleMethod) {
  PointCloud train_cloud, test_cloud;
  const LabelledCloud train = Scene(train_cloud, 1);
  const LabelledCloud test = Scene(test_cloud, 101);
  for (ScaleMethod method : {ScaleMethod::kAdaptive, ScaleMethod::kAdaptiveGrid, ScaleMethod::kFixed,
                             ScaleMethod::kMultiScale, ScaleMethod::kMultiJoint}) {
    const TrainResult t = TrainClassifier({train}, SmallTraining(method));
    EXPECT_TRUE(t.missing_classes.empty());
    ASSERT_EQ(t.model.scales.size(), UsesRadii(method) ? 3u : 1u);
    EXPECT_EQ(FormatModel(ParseModel(FormatModel(t.model), "m")), FormatModel(t.model)) << ToString(method);
    std::vector<std::size_t> queries;  // every 4th point
    std::vector<std::uint32_t> truth;
    for (std::size_t i = 0; i < test_cloud.size(); i += 4) {
      queries.push_back(i);
      truth.push_back(test.classes[i]);
    }
    const ClassificationResult r = ClassifyCloud(test_cloud, t.model, queries);
    const ClassificationScores s = ScoreClassification(r.classes, truth);
    for (const ClassScores& c : s.classes)
      EXPECT_GE(*c.recall, 0.85) << ToString(method) << " class " << ClassName(c.class_id);
    EXPECT_GE(s.accuracy, 0.9) << ToString(method);
    for (float conf : r.confidence) ASSERT_TRUE(conf >= 0.0f && conf <= 1.0f);
  }
}

TEST(Classifier, GridNeighbourhoodsSeparateTheSameSceneAndTheModelRecordsThem) {
  PointCloud train_cloud, test_cloud;
  const LabelledCloud train = Scene(train_cloud, 1);
  const LabelledCloud test = Scene(test_cloud, 101);
  for (ScaleMethod method : {ScaleMethod::kAdaptive, ScaleMethod::kMultiJoint}) {
    TrainConfig config = SmallTraining(method);
    config.spec.neighborhoods = NeighborhoodMode::kGrid;
    const TrainResult t = TrainClassifier({train}, config);
    EXPECT_TRUE(t.missing_classes.empty());
    EXPECT_EQ(ParseModel(FormatModel(t.model), "m").spec.neighborhoods, NeighborhoodMode::kGrid);
    std::vector<std::size_t> queries;  // every 4th point
    std::vector<std::uint32_t> truth;
    for (std::size_t i = 0; i < test_cloud.size(); i += 4) {
      queries.push_back(i);
      truth.push_back(test.classes[i]);
    }
    const ClassificationScores s = ScoreClassification(ClassifyCloud(test_cloud, t.model, queries).classes, truth);
    for (const ClassScores& c : s.classes)
      EXPECT_GE(*c.recall, 0.85) << ToString(method) << " class " << ClassName(c.class_id);
    EXPECT_GE(s.accuracy, 0.9) << ToString(method);
  }
}

TEST(Classifier, ModelSurvivesASaveLoadRoundTripBitForBit) {
  PointCloud cloud;
  const LabelledCloud train = Scene(cloud, 1);
  const TrainResult t = TrainClassifier({train}, SmallTraining(ScaleMethod::kMultiScale));
  const std::string text = FormatModel(t.model);
  const ClassifierModel back = ParseModel(text, "m");
  EXPECT_EQ(FormatModel(back), text);
  std::vector<std::size_t> q{10, 5000, 7000};
  const auto a = ClassifyCloud(cloud, t.model, q);
  const auto b = ClassifyCloud(cloud, back, q);
  EXPECT_EQ(a.classes, b.classes);
  EXPECT_EQ(a.confidence, b.confidence);
  // deterministic training
  EXPECT_EQ(FormatModel(TrainClassifier({train}, SmallTraining(ScaleMethod::kMultiScale)).model), text);
}

/// One unit Gaussian per class at x = `means[c]` (class ids 1, 2, ...), equal priors,
/// features used as they are (mean 0, scale 1).
ScaleClassifier UnitGaussians(const std::vector<double>& means) {
  ScaleClassifier sc;
  for (std::size_t c = 0; c < means.size(); ++c) {
    ClassModel m;
    m.class_id = static_cast<std::uint32_t>(c + 1);
    m.prior = 1.0 / static_cast<double>(means.size());
    m.mixture.weights = {1.0};
    m.mixture.means = {Eigen::Vector3d(means[c], 0, 0)};
    m.mixture.covariances = {Eigen::Matrix3d::Identity()};
    sc.classes.push_back(m);
  }
  return sc;
}

TEST(Classifier, JointScalesAddLogLikelihoodsWhereTheMostConfidentScaleWouldDecideAlone) {
  // Three scales, classes at x = 0 (class 1) and x = 2 (class 2). Scale 0 sees x = 0: log-likelihood
  // ratio 2 for class 1 (posterior 0.881). Scales 1 and 2 see x = 1.75: ratio 1.5 each for class 2
  // (posterior 0.818). The most confident scale says class 1; the sum says class 2 by
  // 1.5 + 1.5 − 2 = 1, posterior 1 / (1 + e^−1).
  const std::vector<ScaleClassifier> scales(3, UnitGaussians({0.0, 2.0}));
  const Eigen::Vector3d at_class1(0, 0, 0), between(1.75, 0, 0);
  const PointClass alone = ClassifyFeature(scales[0], at_class1);
  EXPECT_EQ(alone.class_id, 1u);
  EXPECT_NEAR(alone.confidence, 1.0 / (1.0 + std::exp(-2.0)), 1e-6);
  EXPECT_NEAR(ClassifyFeature(scales[1], between).confidence, 1.0 / (1.0 + std::exp(-1.5)), 1e-6);
  const PointClass joint = ClassifyFeaturesJointly(scales, {at_class1, between, between});
  EXPECT_EQ(joint.class_id, 2u);
  EXPECT_NEAR(joint.confidence, 1.0 / (1.0 + std::exp(-1.0)), 1e-6);
  // A scale without a neighbourhood does not vote: the remaining two still say class 2 ...
  const PointClass two = ClassifyFeaturesJointly(scales, {std::nullopt, between, between});
  EXPECT_EQ(two.class_id, 2u);
  EXPECT_NEAR(two.confidence, 1.0 / (1.0 + std::exp(-3.0)), 1e-6);
  // ... and one voting scale alone is Bayes rule at that scale.
  const PointClass one = ClassifyFeaturesJointly(scales, {at_class1, std::nullopt, std::nullopt});
  EXPECT_EQ(one.class_id, alone.class_id);
  EXPECT_FLOAT_EQ(one.confidence, alone.confidence);
  // No scale with features: unclassified; a class missing at a voting scale is left out.
  EXPECT_EQ(ClassifyFeaturesJointly(scales, {std::nullopt, std::nullopt, std::nullopt}).class_id, 0u);
  std::vector<ScaleClassifier> missing = scales;
  missing[2].classes.pop_back();  // class 2 has no mixture at scale 2
  EXPECT_EQ(ClassifyFeaturesJointly(missing, {at_class1, between, between}).class_id, 1u);
  // Scale 2 without a feature: class 2 is back, but 2 against 1.5 for class 1.
  EXPECT_EQ(ClassifyFeaturesJointly(missing, {at_class1, between, std::nullopt}).class_id, 1u);
  EXPECT_THROW(ClassifyFeaturesJointly(scales, {at_class1}), std::invalid_argument);
}

std::string ModelError(const std::string& text) {
  try {
    ParseModel(text, "model.txt");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModelFileBadInput, MismatchedOrCorruptModelsNameTheLine) {
  PointCloud cloud;
  const LabelledCloud train = Scene(cloud, 1);
  const std::string good = FormatModel(TrainClassifier({train}, SmallTraining(ScaleMethod::kFixed)).model);
  EXPECT_EQ(ModelError(""), "model.txt: ends before the 'facet-classify-model' line");
  EXPECT_EQ(ModelError("ply\nformat ascii 1.0\n"),
            "model.txt:1: expected 'facet-classify-model', found 'ply'");
  std::string v2 = good;
  v2.replace(0, v2.find('\n'), "facet-classify-model 2");
  EXPECT_EQ(ModelError(v2), "model.txt:1: model version 2 is not supported (this build reads version 1)");
  EXPECT_EQ(ModelError(good.substr(0, good.size() / 2)).rfind("model.txt:", 0), 0u);
  std::string corrupt = good;
  corrupt.replace(corrupt.find("component ") + 10, 1, "x");
  EXPECT_NE(ModelError(corrupt).find("is not a valid number"), std::string::npos) << ModelError(corrupt);
  std::string method = good;
  method.replace(method.find("method fixed"), 12, "method magic");
  EXPECT_NE(ModelError(method).find("scale method must be"), std::string::npos);
  // a covariance that is not positive definite: negate the first variance
  std::string cov = good;
  const std::size_t line = cov.find("component ");
  std::size_t pos = line;
  for (int t = 0; t < 5; ++t) pos = cov.find(' ', pos + 1);
  cov.insert(pos + 1, "-");
  EXPECT_NE(ModelError(cov).find("not symmetric positive definite"), std::string::npos) << ModelError(cov);
  EXPECT_EQ(ModelError(good + "extra\n"), "model.txt: unexpected content after 'end'");
  EXPECT_THROW(LoadModel(facet::testing::ScratchDir() / "absent.model"), IoError);
}

TEST(ClassifierBadInput, NoUsableLabelsOrMismatchedLabelsThrowAndDegeneratePointsAreUnclassified) {
  PointCloud cloud;
  testing::AddPlane(cloud, 10, 0.1, 0.0, 1);
  testing::Finish(cloud);
  LabelledCloud none{&cloud, std::vector<std::uint32_t>(cloud.size(), 0)};
  EXPECT_THROW(TrainClassifier({none}, SmallTraining(ScaleMethod::kFixed)), std::invalid_argument);
  LabelledCloud short_labels{&cloud, {1, 2}};
  EXPECT_THROW(TrainClassifier({short_labels}, SmallTraining(ScaleMethod::kFixed)), std::invalid_argument);

  PointCloud train_cloud;
  const LabelledCloud train = Scene(train_cloud, 1);
  const TrainResult t = TrainClassifier({train}, SmallTraining(ScaleMethod::kAdaptive));
  PointCloud odd;
  odd.points = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(std::nanf(""), 0, 0), Eigen::Vector3f(1, 1, 1)};
  testing::Finish(odd);
  const ClassificationResult r = ClassifyCloud(odd, t.model);  // 3 points: too few neighbours
  EXPECT_EQ(r.classes, (std::vector<std::uint32_t>{0, 0, 0}));
  EXPECT_EQ(r.scales[1].status, ScaleStatus::kInvalidPoint);
  EXPECT_EQ(r.counts[0], 3u);
}

TEST(LabelMap, TheShippedOaklandMapFollowsTheIssue) {
  const LabelMap m =
      ReadLabelMap(std::filesystem::path(FACET_SOURCE_DIR) / "config/label-maps/oakland-3class.txt");
  EXPECT_EQ(m.to_class.size(), 7u + 8u + 18u + 12u);
  for (std::uint32_t id = 1300; id <= 1306; ++id) EXPECT_EQ(m(id), 1u) << id;
  for (std::uint32_t id : {1200u, 1203u, 1207u, 1400u, 1417u}) EXPECT_EQ(m(id), 2u) << id;
  for (std::uint32_t id : {1100u, 1107u, 1110u, 1112u, 1115u, 1116u}) EXPECT_EQ(m(id), 3u) << id;
  for (std::uint32_t id : {1001u, 1108u, 1111u, 1208u, 1307u, 1418u, 1501u, 9999u})
    EXPECT_EQ(m(id), 0u) << id;
}

}  // namespace
}  // namespace facet::classify
