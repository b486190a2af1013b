#include "facet/classify/grid_scales.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "facet/classify/classifier.hpp"
#include "facet/classify/confusion.hpp"
#include "facet/classify/model_io.hpp"
#include "facet/core/error.hpp"
#include "synthetic_clouds.hpp"

namespace facet::classify {
namespace {

std::vector<std::size_t> Every(std::size_t n, std::size_t step, std::size_t first = 0) {
  std::vector<std::size_t> q;
  for (std::size_t i = first; i < n; i += step) q.push_back(i);
  return q;
}

PointCloud NoisyPlane() {
  PointCloud c;
  testing::AddPlane(c, 80, 0.02, 0.002, 7);
  testing::Finish(c);
  c.sensor_pose.translation = Eigen::Vector3d(0.8, 0.8, 5.0);
  return c;
}

TEST(GridScales, PlaneGivesTheTrueNormalAndAScaleNearTheExactOne) {
  const PointCloud c = NoisyPlane();
  ScaleSelectionConfig config;
  config.assumed_range_m = 5.0;
  GridScaleConfig grid;
  grid.share_cell_m = 0.0;
  std::vector<std::size_t> queries;
  for (int i = 20; i < 60; i += 5)
    for (int j = 20; j < 60; j += 5) queries.push_back(static_cast<std::size_t>(i * 80 + j));
  const auto fast = GridSelectScales(c, queries, config, grid);
  const auto exact = SelectScales(c, queries, config);
  ASSERT_EQ(fast.points.size(), queries.size());
  double k_fast = 0, k_exact = 0, cos_sum = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const PointScale& s = fast.points[q];
    ASSERT_TRUE(s.status == ScaleStatus::kConverged || s.status == ScaleStatus::kMaxIterations)
        << ToString(s.status);
    EXPECT_GT(s.normal.z(), std::cos(10.0 * std::numbers::pi / 180.0));  // towards the sensor above
    cos_sum += s.normal.z();
    EXPECT_GE(s.k, config.k_min);
    EXPECT_LE(s.k, 2 * config.k_threshold);
    // A plane: surface-ness dominates.
    const Eigen::Vector3d f = SaliencyFeatures(s.eigenvalues, FeatureNormalization::kSum);
    EXPECT_GT(f(1), f(0));
    EXPECT_GT(f(1), f(2));
    k_fast += s.k;
    k_exact += exact.points[q].k;
  }
  EXPECT_GT(cos_sum / static_cast<double>(queries.size()), std::cos(3.0 * std::numbers::pi / 180.0));
  // Discrete levels √2 apart in radius (2× in k on a surface): the mean k within a factor 2.
  EXPECT_GT(k_fast, 0.5 * k_exact);
  EXPECT_LT(k_fast, 2.0 * k_exact);
  EXPECT_EQ(fast.degenerate, 0u);
}

TEST(GridScales, MoreSensorNoiseGivesALargerSupportAndASphereASmallerOne) {
  const PointCloud plane = NoisyPlane();
  ScaleSelectionConfig config;
  config.assumed_range_m = 5.0;
  const std::vector<std::size_t> queries = Every(plane.size(), 97, 2000);
  const auto mean_k = [](const ScaleSelectionResult& r) {
    double k = 0;
    for (const auto& s : r.points) k += s.k;
    return k / static_cast<double>(r.points.size());
  };
  const double quiet = mean_k(GridSelectScales(plane, queries, config, {}));
  ScaleSelectionConfig loud = config;
  loud.noise.sigma_near_m *= 10;
  loud.noise.sigma_far_m *= 10;
  EXPECT_GT(mean_k(GridSelectScales(plane, queries, loud, {})), 2.0 * quiet);
  // A sphere of radius 0.15 m against a plane of the same spacing (0.0084 m), as the exact test.
  PointCloud c;
  testing::AddSphere(c, 4000, 0.15, Eigen::Vector3f::Zero());
  testing::AddPlane(c, 80, 0.0084, 0.0005, 3, Eigen::Vector3f(2, 0, 0));
  testing::Finish(c);
  config.assumed_range_m = 2.0;
  const auto sphere = GridSelectScales(c, Every(4000, 211, 50), config, {});
  std::vector<std::size_t> plane_queries;
  for (int i = 30; i < 50; i += 4) plane_queries.push_back(static_cast<std::size_t>(4000 + i * 80 + 40));
  EXPECT_LT(mean_k(sphere), 0.5 * mean_k(GridSelectScales(c, plane_queries, config, {})));
}

TEST(GridScales, FixedRadiiFollowTheExactNeighbourhoodsOnAPlaneALineAndAScatter) {
  PointCloud c;
  testing::AddPlane(c, 80, 0.02, 0.002, 3);
  const std::size_t plane_end = c.size();
  testing::AddLine(c, 400, 0.005, 0.001, 4, Eigen::Vector3f(0.0f, 0.5f, 1.0f));
  const std::size_t line_end = c.size();
  testing::AddScatter(c, 4000, 0.4, 5, Eigen::Vector3f(3.0f, 0.0f, 0.0f));
  testing::Finish(c);
  const std::vector<double> radii = {0.05, 0.1};
  const std::vector<std::size_t> queries = {40 * 80 + 40, plane_end + 200, line_end + 100, line_end + 2000};
  GridScaleConfig grid;
  grid.share_cell_m = 0.0;
  const auto fast = GridMultiRadiusScales(c, queries, radii, {}, grid);
  const search::KdTree tree(c);
  const auto exact = MultiRadiusScales(c, tree, queries, radii, {});
  ASSERT_EQ(fast.size(), 2u);
  for (std::size_t r = 0; r < radii.size(); ++r)
    for (std::size_t q = 0; q < queries.size(); ++q) {
      const PointScale& f = fast[r].points[q];
      const PointScale& e = exact[r].points[q];
      ASSERT_TRUE(HasEigenvalues(f.status)) << r << " " << q;
      EXPECT_FLOAT_EQ(f.radius_m, static_cast<float>(radii[r]));
      const Eigen::Vector3d ff = SaliencyFeatures(f.eigenvalues, FeatureNormalization::kSum);
      const Eigen::Vector3d fe = SaliencyFeatures(e.eigenvalues, FeatureNormalization::kSum);
      Eigen::Index dominant_fast = 0, dominant_exact = 0;
      ff.maxCoeff(&dominant_fast);
      fe.maxCoeff(&dominant_exact);
      EXPECT_EQ(dominant_fast, dominant_exact) << "radius " << radii[r] << " query " << q;
      if (q == 0) {
        EXPECT_GT(std::abs(f.normal.z()), 0.99f);
      }
    }
  // On a plane of random points the square of the disc's area holds as many points on average
  // (the lattice above would count its rows, not the area).
  PointCloud random_plane;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.6f);
  for (int i = 0; i < 6400; ++i) random_plane.points.emplace_back(u(rng), u(rng), 0.0f);
  testing::Finish(random_plane);
  const std::vector<std::size_t> plane = Every(random_plane.size(), 7);
  std::vector<std::size_t> inner;
  for (std::size_t i : plane)
    if ((random_plane.points[i].head<2>() - Eigen::Vector2f(0.8f, 0.8f)).cwiseAbs().maxCoeff() < 0.6f)
      inner.push_back(i);
  const search::KdTree plane_tree(random_plane);
  const auto fast_plane = GridMultiRadiusScales(random_plane, inner, radii, {}, grid);
  const auto exact_plane = MultiRadiusScales(random_plane, plane_tree, inner, radii, {});
  for (std::size_t r = 0; r < radii.size(); ++r) {
    double kf = 0, ke = 0;
    for (std::size_t q = 0; q < inner.size(); ++q) {
      kf += fast_plane[r].points[q].k;
      ke += exact_plane[r].points[q].k;
    }
    EXPECT_NEAR(kf / ke, 1.0, 0.05) << "radius " << radii[r];
  }
}

TEST(GridScales, PointsOfOneShareCellShareTheirScaleAndNormalsFaceTheSensorPerPoint) {
  const PointCloud c = NoisyPlane();
  ScaleSelectionConfig config;
  config.assumed_range_m = 5.0;
  GridScaleConfig grid;
  grid.share_cell_m = 0.1;  // 5 × 5 points of the plane per cell
  const std::size_t a = 41 * 80 + 41, b = 42 * 80 + 42;  // (0.82, 0.82), (0.84, 0.84): one 0.1 m cell
  const auto shared = GridSelectScales(c, {a, b}, config, grid);
  EXPECT_EQ(shared.points[0].eigenvalues, shared.points[1].eigenvalues);
  EXPECT_EQ(shared.points[0].k, shared.points[1].k);
  grid.share_cell_m = 0.0;
  const auto own = GridSelectScales(c, {a, b}, config, grid);
  EXPECT_NE(own.points[0].eigenvalues, own.points[1].eigenvalues);
  // The same neighbourhood under a sensor below the plane: the normal flips.
  PointCloud below = c;
  below.sensor_pose.translation.z() = -5.0;
  EXPECT_LT(GridSelectScales(below, {a}, config, {}).points[0].normal.z(), -0.99f);
  EXPECT_GT(GridSelectScales(c, {a}, config, {}).points[0].normal.z(), 0.99f);
  // Deterministic, and a point's scale does not depend on the other queries.
  const auto again = GridSelectScales(c, Every(c.size(), 1), config, {});
  EXPECT_EQ(again.points[a].eigenvalues, GridSelectScales(c, {a}, config, {}).points[0].eigenvalues);
}

TEST(GridScales, CubesSharedBetweenQueriesGiveEachPointsOwnResult) {
  // Within one call every level's cube is computed once per distinct block and reused by the
  // queries that fall on it: the batch must equal one call per point, bit for bit, on a scene
  // with a plane, a line, a scatter and a sphere (several levels, several statuses), with and
  // without share cells, for 4³ and 2³ cubes.
  PointCloud c;
  testing::AddPlane(c, 40, 0.03, 0.002, 3);
  testing::AddLine(c, 60, 0.02, 0.001, 4, Eigen::Vector3f(0.0f, 1.5f, 0.3f));
  testing::AddScatter(c, 150, 0.6, 5, Eigen::Vector3f(1.5f, 0.0f, 0.0f));
  testing::AddSphere(c, 300, 0.2, Eigen::Vector3f(0.6f, 0.6f, 0.5f));
  for (int i = 0; i < 3; ++i) c.points.emplace_back(3.0f, 3.0f, 3.0f);  // isolated: too few neighbours
  testing::Finish(c);
  c.sensor_pose.translation = Eigen::Vector3d(0.5, 0.5, 4.0);
  ScaleSelectionConfig config;
  config.assumed_range_m = 5.0;
  std::size_t statuses = 0;
  for (const double share : {0.0, 0.05})
    for (const int cells : {4, 2}) {
      GridScaleConfig grid;
      grid.share_cell_m = share;
      grid.cells_per_side = cells;
      std::vector<std::size_t> queries = Every(c.size(), 29, 3);
      queries.push_back(c.size() - 1);
      const auto batch = GridSelectScales(c, queries, config, grid);
      std::array<bool, 6> seen{};
      for (std::size_t qi = 0; qi < queries.size(); ++qi) {
        const PointScale one = GridSelectScales(c, {queries[qi]}, config, grid).points[0];
        const PointScale& b = batch.points[qi];
        ASSERT_EQ(b.status, one.status) << "query " << queries[qi];
        EXPECT_EQ(b.k, one.k);
        EXPECT_EQ(b.radius_m, one.radius_m);
        EXPECT_EQ(b.iterations, one.iterations);
        EXPECT_EQ(b.eigenvalues, one.eigenvalues);
        if (b.status == ScaleStatus::kConverged) {
          EXPECT_EQ(b.normal, one.normal);
        }
        seen[static_cast<std::size_t>(b.status)] = true;
      }
      statuses = std::max<std::size_t>(statuses, static_cast<std::size_t>(std::count(seen.begin(), seen.end(), true)));
    }
  EXPECT_GE(statuses, 2u);  // not only one kind of neighbourhood
}

TEST(GridScalesBadInput, DegenerateNeighbourhoodsAreStatusesBadQueriesAndConfigsThrow) {
  PointCloud c;
  for (int i = 0; i < 40; ++i) c.points.emplace_back(1.0f, 1.0f, 1.0f);                  // duplicates
  for (int i = 0; i < 4; ++i) c.points.emplace_back(50.0f + 0.01f * static_cast<float>(i), 0.0f, 0.0f);  // too few
  for (int i = 0; i < 60; ++i) c.points.emplace_back(-20.0f + 0.01f * static_cast<float>(i), 0.0f, 0.0f);  // collinear
  c.points.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f);             // invalid
  testing::Finish(c);
  ScaleSelectionConfig config;
  config.assumed_range_m = 5.0;
  GridScaleConfig grid;
  grid.share_cell_m = 0.0;
  const auto r = GridSelectScales(c, {0, 41, 70, 104}, config, grid);
  EXPECT_EQ(r.points[0].status, ScaleStatus::kDuplicates);
  EXPECT_EQ(r.points[1].status, ScaleStatus::kTooFewNeighbors);
  EXPECT_EQ(r.points[2].status, ScaleStatus::kCollinear);
  EXPECT_GT(r.points[2].eigenvalues(2), 0.0);
  EXPECT_TRUE(std::isnan(r.points[2].normal.x()));
  EXPECT_EQ(r.points[3].status, ScaleStatus::kInvalidPoint);
  EXPECT_EQ(r.degenerate, 3u);
  const auto fixed = GridMultiRadiusScales(c, {0, 41, 70, 104}, {0.1}, {}, grid);
  EXPECT_EQ(fixed[0].points[0].status, ScaleStatus::kDuplicates);
  EXPECT_EQ(fixed[0].points[1].status, ScaleStatus::kTooFewNeighbors);
  EXPECT_EQ(fixed[0].points[2].status, ScaleStatus::kCollinear);
  EXPECT_EQ(fixed[0].points[3].status, ScaleStatus::kInvalidPoint);
  EXPECT_THROW(GridSelectScales(c, {c.size()}, config, grid), std::invalid_argument);
  EXPECT_THROW(GridMultiRadiusScales(c, {c.size()}, {0.1}, {}, grid), std::invalid_argument);
  EXPECT_THROW(GridMultiRadiusScales(c, {0}, {}, {}, grid), std::invalid_argument);
  EXPECT_THROW(GridMultiRadiusScales(c, {0}, {-0.1}, {}, grid), std::invalid_argument);
  GridScaleConfig bad;
  bad.share_cell_m = -1.0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  bad = {};
  bad.max_radius_m = bad.min_radius_m;
  EXPECT_THROW(GridSelectScales(c, {0}, config, bad), std::invalid_argument);
  bad = {};
  bad.min_radius_m = std::nan("");
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  // A cloud too wide for its finest cell is an error, not an overflow of the cell indices.
  PointCloud wide;
  wide.points = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(3e7f, 0, 0)};
  testing::Finish(wide);
  EXPECT_THROW(GridSelectScales(wide, {0}, config, {}), std::invalid_argument);
  // Empty and all-invalid clouds: no point, no error.
  EXPECT_TRUE(GridSelectScales(PointCloud{}, {}, config, {}).points.empty());
  PointCloud nan;
  nan.points = {Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN())};
  testing::Finish(nan);
  EXPECT_EQ(GridMultiRadiusScales(nan, {0}, {0.1}, {}, {})[0].points[0].status, ScaleStatus::kInvalidPoint);
}

TEST(GridScales, ModelsRecordTheNeighbourhoodsAndOldModelFilesMeanExact) {
  ClassifierModel m;
  m.spec.method = ScaleMethod::kFixed;
  m.spec.neighborhoods = NeighborhoodMode::kGrid;
  m.spec.grid.share_cell_m = 0.1;
  ScaleClassifier sc;
  ClassModel cm;
  cm.class_id = 2;
  cm.prior = 1.0;
  cm.mixture.weights = {1.0};
  cm.mixture.means = {Eigen::Vector3d::Zero()};
  cm.mixture.covariances = {Eigen::Matrix3d::Identity()};
  sc.classes = {cm};
  m.scales = {sc};
  const std::string text = FormatModel(m);
  const ClassifierModel back = ParseModel(text, "m");
  EXPECT_EQ(back.spec.neighborhoods, NeighborhoodMode::kGrid);
  EXPECT_DOUBLE_EQ(back.spec.grid.share_cell_m, 0.1);
  EXPECT_EQ(FormatModel(back), text);
  // The first model files have no 'neighborhoods' line: exact searches.
  std::string old = text;
  const std::size_t line = old.find("# neighborhoods");
  old.erase(line, old.find("scales ") - line);
  EXPECT_EQ(ParseModel(old, "m").spec.neighborhoods, NeighborhoodMode::kExact);
  std::string bad = text;
  bad.replace(bad.find("neighborhoods grid"), 18, "neighborhoods mesh");
  try {
    ParseModel(bad, "model.txt");
    ADD_FAILURE() << "accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("neighborhoods must be 'exact' or 'grid'"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).rfind("model.txt:", 0), 0u) << e.what();
  }
  EXPECT_THROW(ParseNeighborhoodMode("kd"), std::invalid_argument);
}

}  // namespace
}  // namespace facet::classify
