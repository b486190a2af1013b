// Ground against non-ground (ISPRS filter test scores) and the real ISPRS reference samples:
// train on the samples of some sites, test on other samples (never on a training file).
#include <gtest/gtest.h>

#include <cstdio>

#include "facet/classify/classifier.hpp"
#include "facet/classify/ground_filter.hpp"
#include "facet/io/pcd.hpp"
#include "support/test_data.hpp"

namespace facet::classify {
namespace {

constexpr const char* kIsprsDir = "isprs-filtertest-terrain/terrain/";

PointCloud CloudOf(const std::vector<Eigen::Vector3f>& points) {
  PointCloud c;
  c.points = points;
  return c;
}

TEST(GroundFilter, LabelsMatchGroundPointsWithMultiplicity) {
  const Eigen::Vector3f a(1, 2, 3), b(4, 5, 6), c(7, 8, 9);
  const PointCloud all = CloudOf({a, b, a, c, a});
  const std::vector<std::uint32_t> labels = GroundLabels(all, CloudOf({a, c, a}), "g.pcd");
  EXPECT_EQ(labels, (std::vector<std::uint32_t>{kGroundClass, kNonGroundClass, kGroundClass, kGroundClass,
                                                kNonGroundClass}));
}

TEST(GroundFilter, MismatchedGroundCloudIsAnErrorNamingIt) {
  const Eigen::Vector3f a(1, 2, 3), b(4, 5, 6);
  const PointCloud all = CloudOf({a, b});
  try {
    GroundLabels(all, CloudOf({a, Eigen::Vector3f(4, 5, 6.5f)}), "samp99-ground.pcd");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samp99-ground.pcd"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GroundLabels(all, CloudOf({a, a}), "twice.pcd"), std::invalid_argument);  // a occurs once
  EXPECT_THROW(GroundLabels(all, CloudOf({Eigen::Vector3f::Constant(NAN)}), "nan.pcd"), std::invalid_argument);
}

TEST(GroundFilter, TypeOneTypeTwoAndTotalErrorByHand) {
  // truth: 4 ground, 2 non-ground; one ground rejected (one of them unclassified counts too), one accepted.
  const std::vector<std::uint32_t> truth = {2, 2, 2, 2, 1, 1};
  const std::vector<std::uint32_t> pred = {2, 1, 0, 2, 2, 1};
  const GroundFilterScores s = ScoreGroundFilter(pred, truth);
  EXPECT_EQ(s.ground, 4u);
  EXPECT_EQ(s.non_ground, 2u);
  EXPECT_EQ(s.ground_rejected, 2u);
  EXPECT_EQ(s.non_ground_accepted, 1u);
  EXPECT_DOUBLE_EQ(s.type1, 0.5);
  EXPECT_DOUBLE_EQ(s.type2, 0.5);
  EXPECT_DOUBLE_EQ(s.total, 0.5);
  EXPECT_THROW(ScoreGroundFilter({2}, truth), std::invalid_argument);
}

struct Sample {
  PointCloud cloud;
  std::vector<std::uint32_t> labels;
};

Sample LoadSample(const std::filesystem::path& dir, const std::string& id) {
  Sample s;
  s.cloud = io::ReadPcd(dir / ("samp" + id + "-utm.pcd"));
  const std::string ground = "samp" + id + "-utm-ground.pcd";
  s.labels = GroundLabels(s.cloud, io::ReadPcd(dir / ground), ground);
  return s;
}

/// Airborne data has no sensor origin in these files: σn at the far end of the seed's calibration.
TrainConfig IsprsTrainConfig() {
  TrainConfig config;
  config.spec.selection.assumed_range_m = 60.0;
  config.max_queries_per_cloud = 3000;
  config.em.max_iterations = 50;
  return config;
}

TEST(IsprsReal, TrainedOnOneSiteBeatsTheAllGroundAnswerOnAnother) {
  FACET_REQUIRE_SHARED(train_path, std::string(kIsprsDir) + "samp21-utm.pcd");
  FACET_REQUIRE_SHARED(test_path, std::string(kIsprsDir) + "samp11-utm.pcd");
  const std::filesystem::path dir = train_path.parent_path();
  const Sample train = LoadSample(dir, "21");
  const Sample test = LoadSample(dir, "11");
  const TrainResult t = TrainClassifier({LabelledCloud{&train.cloud, train.labels}}, IsprsTrainConfig());
  const GroundFilterScores s = ScoreGroundFilter(ClassifyCloud(test.cloud, t.model).classes, test.labels);
  std::printf("samp21 -> samp11: type I %.4f type II %.4f total %.4f\n", s.type1, s.type2, s.total);
  // Calling everything ground errs on every non-ground point; the classifier must do better.
  const double all_ground = static_cast<double>(s.non_ground) / static_cast<double>(s.ground + s.non_ground);
  EXPECT_LT(s.total, all_ground);
  EXPECT_LT(s.type1, 0.5);
}

// The table of docs/classification.md (about a minute; run with --gtest_also_run_disabled_tests):
// leave one site out, train on the samples of the other sites, score every sample of that site.
TEST(IsprsReal, DISABLED_LeaveOneSiteOutTable) {
  FACET_REQUIRE_SHARED(first, std::string(kIsprsDir) + "samp11-utm.pcd");
  const std::filesystem::path dir = first.parent_path();
  const std::vector<std::vector<std::string>> sites = {{"11", "12"}, {"21", "22", "23", "24"}, {"31"}, {"41", "42"}};
  std::vector<std::vector<Sample>> data(sites.size());
  for (std::size_t s = 0; s < sites.size(); ++s)
    for (const auto& id : sites[s])
      if (std::filesystem::exists(dir / ("samp" + id + "-utm.pcd"))) data[s].push_back(LoadSample(dir, id));
  struct Method {
    const char* name;
    ScaleMethod method;
    std::vector<double> radii;
  };
  for (const Method& m : {Method{"adaptive", ScaleMethod::kAdaptive, {}},
                          Method{"multi 1,2,4,8 m", ScaleMethod::kMultiScale, {1.0, 2.0, 4.0, 8.0}}}) {
    std::uint64_t wrong = 0, all = 0, g = 0, g_rej = 0, n = 0, n_acc = 0;
    for (std::size_t held = 0; held < sites.size(); ++held) {
      std::vector<LabelledCloud> train;
      for (std::size_t s = 0; s < sites.size(); ++s)
        if (s != held)
          for (const Sample& x : data[s]) train.push_back(LabelledCloud{&x.cloud, x.labels});
      TrainConfig config = IsprsTrainConfig();
      config.spec.method = m.method;
      if (!m.radii.empty()) config.spec.multi_radii_m = m.radii;
      const TrainResult t = TrainClassifier(train, config);
      for (const Sample& x : data[held]) {
        const GroundFilterScores s = ScoreGroundFilter(ClassifyCloud(x.cloud, t.model).classes, x.labels);
        std::printf("%s | site %zu | %zu points | type I %.4f | type II %.4f | total %.4f | non-ground share %.4f\n",
                    m.name, held + 1, x.cloud.size(), s.type1, s.type2, s.total,
                    static_cast<double>(s.non_ground) / static_cast<double>(s.ground + s.non_ground));
        wrong += s.ground_rejected + s.non_ground_accepted;
        all += s.ground + s.non_ground;
        g += s.ground;
        g_rej += s.ground_rejected;
        n += s.non_ground;
        n_acc += s.non_ground_accepted;
      }
    }
    std::printf("%s | all | %llu points | type I %.4f | type II %.4f | total %.4f\n", m.name,
                static_cast<unsigned long long>(all), static_cast<double>(g_rej) / static_cast<double>(g),
                static_cast<double>(n_acc) / static_cast<double>(n),
                static_cast<double>(wrong) / static_cast<double>(all));
    EXPECT_GT(all, 0u);
  }
}

}  // namespace
}  // namespace facet::classify
