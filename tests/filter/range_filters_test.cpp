// Range-image filters on synthetic organized clouds with known outliers, mixed pixels and noise.
#include "facet/filter/range_filters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "facet/filter/filter_stage.hpp"

namespace facet::filter {
namespace {

// A surface at constant range `depth` (a sphere around the camera, so a window's true ranges are
// equal) seen by a 40×30 pinhole (f = 40 px), amplitude 1000.
PointCloud Wall(double depth, double noise_sigma = 0.0, std::uint64_t seed = 1) {
  PointCloud c = PointCloud::Organized(40, 30);
  c.intensity.assign(c.size(), 1000.0f);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::uint32_t v = 0; v < 30; ++v)
    for (std::uint32_t u = 0; u < 40; ++u) {
      const Eigen::Vector3d ray((u - 19.5) / 40.0, (v - 14.5) / 40.0, 1.0);
      c.points[c.Index(u, v)] = (ray.normalized() * (depth + noise_sigma * n(rng))).cast<float>();
    }
  return c;
}

double RangeStd(const PointCloud& c, double depth) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.IsValid(i)) {
      const double r = c.points[i].norm();
      sum += (r - depth) * (r - depth);
      ++n;
    }
  return std::sqrt(sum / static_cast<double>(n));
}

TEST(AmplitudeFilter, DropsExactlyThePixelsOutsideTheThresholds) {
  PointCloud c = Wall(2.0);
  c.intensity[3] = 10;     // weak return
  c.intensity[7] = 65000;  // saturated / multipath
  c.intensity[9] = NAN;
  const FilterResult r = FilterAmplitude(c);
  EXPECT_EQ(r.removed, 3u);
  EXPECT_FALSE(c.IsValid(3));
  EXPECT_FALSE(c.IsValid(7));
  EXPECT_FALSE(c.IsValid(9));
  EXPECT_EQ(c.CountValid(), c.size() - 3);
  PointCloud bare = Wall(2.0);
  bare.intensity.clear();
  EXPECT_EQ(FilterAmplitude(bare).status, FilterStatus::kNoAmplitude);
  AmplitudeFilterConfig bad;
  bad.max_amplitude = bad.min_amplitude;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

TEST(MedianFilter, RemovesSpikesAndReducesNoiseWithBothWindows) {
  for (std::uint32_t window : {3u, 5u}) {
    SCOPED_TRACE(window);
    PointCloud c = Wall(2.0, 0.01);
    const double before = RangeStd(c, 2.0);
    c.points[c.Index(20, 15)] *= 1.5f;  // a spike 1 m behind the wall: its own surface is absent
    MedianFilterConfig config;
    config.window = window;
    const FilterResult r = FilterMedian(c, config);
    EXPECT_EQ(r.status, FilterStatus::kOk);
    EXPECT_FALSE(c.IsValid(c.Index(20, 15)));  // isolated: no support within max_jump_m
    const double after = RangeStd(c, 2.0);
    EXPECT_LT(after, (window == 3 ? 0.7 : 0.5) * before) << before << " -> " << after;
  }
  MedianFilterConfig bad;
  bad.window = 4;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
  PointCloud flat = PointCloud::Unorganized(5);
  EXPECT_EQ(FilterMedian(flat).status, FilterStatus::kNotOrganized);
}

TEST(MedianFilter, EqualsTheSortedMedianOfEachWindow) {
  // Oracle: every interior pixel of a noisy surface gets the middle of its sorted 3×3 ranges.
  PointCloud c = Wall(2.0, 0.01, 4);
  const PointCloud before = c;
  FilterMedian(c);
  for (std::uint32_t v = 1; v + 1 < 30; ++v)
    for (std::uint32_t u = 1; u + 1 < 40; ++u) {
      std::vector<float> r;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) r.push_back(before.At(u + du, v + dv).norm());
      std::sort(r.begin(), r.end());
      ASSERT_NEAR(c.At(u, v).norm(), r[4], 1e-5) << u << "," << v;
    }
}

TEST(MedianFilter, KeepsAThinBarInFrontOfTheBackground) {
  PointCloud c = Wall(3.0);
  for (std::uint32_t v = 0; v < 30; ++v) c.points[c.Index(10, v)] *= 0.5f;  // a 1-pixel bar at 1.5 m
  FilterMedian(c);
  for (std::uint32_t v = 1; v + 1 < 30; ++v) {
    ASSERT_TRUE(c.IsValid(c.Index(10, v)));
    EXPECT_NEAR(c.At(10, v).norm(), 1.5f, 1e-5);  // not pulled back to the wall
  }
}

TEST(RangeGate, KeepsOnlyTheNearPoints) {
  PointCloud c = Wall(2.0);
  for (std::uint32_t u = 0; u < 40; ++u) c.points[c.Index(u, 0)] *= 0.4f;  // row 0 at 0.8 m
  const FilterResult r = GateRange(c);
  EXPECT_EQ(c.CountValid(), 40u);
  EXPECT_EQ(r.removed, c.size() - 40);
  RangeGateConfig bad;
  bad.max_range_m = 0;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

TEST(DepthEdges, RemovesMixedPixelsButKeepsBothSidesOfTheEdge) {
  PointCloud c = Wall(3.0);
  for (std::uint32_t v = 0; v < 30; ++v)
    for (std::uint32_t u = 0; u < 20; ++u) c.points[c.Index(u, v)] *= 1.0f / 3.0f;    // left half at 1 m
  for (std::uint32_t v = 0; v < 30; v += 3) c.points[c.Index(20, v)] *= 2.0f / 3.0f;  // mixed: 2 m
  const FilterResult r = RemoveDepthEdges(c);
  EXPECT_EQ(r.removed, 10u);
  for (std::uint32_t v = 0; v < 30; ++v) {
    EXPECT_EQ(c.IsValid(c.Index(20, v)), v % 3 != 0) << v;
    EXPECT_TRUE(c.IsValid(c.Index(19, v)));
    EXPECT_TRUE(c.IsValid(c.Index(21, v)));
  }
}

TEST(FilterStage, ChainsTheFiltersAndReportsEachStep) {
  PointCloud c = Wall(0.5, 0.005);
  c.intensity[0] = 1;
  c.points[c.Index(10, 10)] *= 1.8f;  // a spike at 0.9 m, inside the gate
  FilterStageConfig config;
  config.range_gate = true;
  const FilterStageResult r = RunFilterStage(c, config);
  EXPECT_EQ(r.status, FilterStatus::kOk);
  EXPECT_EQ(r.removed_amplitude, 1u);
  EXPECT_GE(r.removed_depth_edges + r.removed_median, 1u);
  EXPECT_FALSE(c.IsValid(c.Index(10, 10)));
  EXPECT_EQ(r.output_valid, c.CountValid());
  EXPECT_EQ(r.input_valid - r.output_valid,
            r.removed_amplitude + r.removed_depth_edges + r.removed_median + r.removed_range_gate);
  PointCloud empty;
  EXPECT_EQ(RunFilterStage(empty).status, FilterStatus::kEmpty);
  PointCloud unorganized = PointCloud::Unorganized(10);
  unorganized.intensity.assign(10, 1000.0f);
  EXPECT_EQ(RunFilterStage(unorganized).status, FilterStatus::kNotOrganized);
}

// The fused stage (one range image, points moved once) against the four filters run one after
// the other on the cloud, on a noisy wall with a step, spikes and low-amplitude pixels.
TEST(FilterStage, FusedEqualsTheFiltersOneAfterTheOther) {
  PointCloud c = Wall(0.8, 0.01, 4);
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<std::size_t> pixel(0, c.size() - 1);
  for (std::uint32_t v = 0; v < 30; ++v)
    for (std::uint32_t u = 25; u < 40; ++u) c.points[c.Index(u, v)] *= 1.5f;  // a step to 1.2 m
  for (int k = 0; k < 40; ++k) c.points[pixel(rng)] *= 0.6f;                 // spikes
  for (int k = 0; k < 40; ++k) c.intensity[pixel(rng)] = 10.0f;              // weak returns
  FilterStageConfig config;
  config.range_gate = true;
  config.range_gate_config.max_range_m = 1.1;
  PointCloud fused = c, chained = c;
  const FilterStageResult r = RunFilterStage(fused, config);
  std::size_t removed = GateRange(chained, config.range_gate_config).removed;
  removed += FilterAmplitude(chained, config.amplitude_config).removed;
  removed += RemoveDepthEdges(chained, config.depth_edge_config).removed;
  removed += FilterMedian(chained, config.median_config).removed;
  EXPECT_EQ(r.input_valid - r.output_valid, removed);
  EXPECT_GT(removed, 100u);
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(fused.IsValid(i), chained.IsValid(i)) << i;
    if (fused.IsValid(i)) {
      EXPECT_LT((fused.points[i] - chained.points[i]).norm(), 1e-6f) << i;
    }
  }
}

}  // namespace
}  // namespace facet::filter
