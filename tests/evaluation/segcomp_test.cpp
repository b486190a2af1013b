#include "facet/evaluation/segcomp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace facet::evaluation {
namespace {

using Labels = std::vector<std::uint32_t>;

// A W×H label image from a function of (u, v).
template <typename F>
Labels Image(std::uint32_t w, std::uint32_t h, F f) {
  Labels l(static_cast<std::size_t>(w) * h);
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) l[v * w + u] = f(u, v);
  return l;
}

TEST(SegComp, IdenticalSegmentationsAreAllCorrect) {
  const Labels gt = Image(20, 10, [](auto u, auto) { return u < 10 ? 1u : 2u; });
  const Labels ms = Image(20, 10, [](auto u, auto) { return u < 10 ? 7u : 9u; });  // labels need not match
  const SegCompResult r = CompareSegmentations(ms, gt, nullptr);
  EXPECT_EQ(r.correct, 2u);
  EXPECT_EQ(r.over_segmented + r.under_segmented + r.missed + r.noise, 0u);
}

TEST(SegComp, SplitRegionIsOverSegmentation) {
  const Labels gt = Image(20, 10, [](auto, auto) { return 1u; });
  const Labels ms = Image(20, 10, [](auto u, auto) { return u < 10 ? 1u : 2u; });
  const SegCompResult r = CompareSegmentations(ms, gt, nullptr);
  EXPECT_EQ(r.over_segmented, 1u);
  EXPECT_EQ(r.correct + r.missed + r.noise + r.under_segmented, 0u);
}

TEST(SegComp, MergedRegionsAreUnderSegmentation) {
  const Labels gt = Image(20, 10, [](auto u, auto) { return u < 10 ? 1u : 2u; });
  const Labels ms = Image(20, 10, [](auto, auto) { return 5u; });
  const SegCompResult r = CompareSegmentations(ms, gt, nullptr);
  EXPECT_EQ(r.under_segmented, 1u);
  EXPECT_EQ(r.correct + r.missed + r.noise + r.over_segmented, 0u);
}

TEST(SegComp, MissedNoiseAndUnlabelledTruth) {
  // GT: region 1 left half, region 2 right half, column 19 unlabelled (0).
  const Labels gt = Image(20, 10, [](auto u, auto) { return u == 19 ? 0u : (u < 10 ? 1u : 2u); });
  // MS: region 1 correct; region 2 left unexplained except a checkerboard of two labels (noise);
  // a machine region that lies only on unlabelled truth is ignored.
  const Labels ms = Image(20, 10, [](auto u, auto v) {
    if (u == 19) return 8u;
    if (u < 10) return 3u;
    if (u < 12) return (u + v) % 2 == 0 ? 4u : 0u;
    return 0u;
  });
  const SegCompResult r = CompareSegmentations(ms, gt, nullptr);
  EXPECT_EQ(r.truth_regions, 2u);
  EXPECT_EQ(r.machine_regions, 2u);  // label 8 lies on unlabelled truth only
  EXPECT_EQ(r.correct, 1u);
  EXPECT_EQ(r.missed, 1u);
  EXPECT_EQ(r.missed_labels, (Labels{2}));
  EXPECT_EQ(r.noise, 1u);
  EXPECT_EQ(r.noise_labels, (Labels{4}));
}

TEST(SegComp, ToleranceDecidesCorrectDetection) {
  // Machine region covers 85 of the 100 truth pixels and nothing else.
  const Labels gt = Image(10, 10, [](auto, auto) { return 1u; });
  const Labels ms = Image(10, 10, [](auto u, auto v) { return v * 10 + u < 85 ? 1u : 0u; });
  const auto sweep = SweepTolerance(ms, gt, {0.6, 0.8, 0.85, 0.9, 0.95});
  ASSERT_EQ(sweep.size(), 5u);
  EXPECT_EQ(sweep[0].correct, 1u);
  EXPECT_EQ(sweep[1].correct, 1u);
  EXPECT_EQ(sweep[2].correct, 1u);
  EXPECT_EQ(sweep[3].correct, 0u);
  EXPECT_EQ(sweep[3].missed, 1u);
  EXPECT_EQ(sweep[3].noise, 1u);
  EXPECT_EQ(sweep[4].correct, 0u);
}

// Two walls meeting at a right angle, seen as an organized grid.
PointCloud Corner(std::uint32_t w, std::uint32_t h) {
  PointCloud c = PointCloud::Organized(w, h);
  c.sensor_pose.translation = Eigen::Vector3d(2, 2, 5);
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) {
      const double s = 0.1 * u, t = 0.1 * v;
      const Eigen::Vector3d p = u < w / 2 ? Eigen::Vector3d(s, t, 0.0)
                                          : Eigen::Vector3d(0.1 * (w / 2), t, (s - 0.1 * (w / 2)));
      c.points[c.Index(u, v)] = p.cast<float>();
    }
  return c;
}

TEST(SegComp, AngleErrorIsZeroForPerfectPlanesAndMeasuresWrongOnes) {
  const std::uint32_t w = 20, h = 10;
  const Labels gt = Image(w, h, [w](auto u, auto) { return u < w / 2 ? 1u : 2u; });
  PointCloud cloud = Corner(w, h);
  SegCompResult r = CompareSegmentations(gt, gt, &cloud);
  ASSERT_EQ(r.angle_pairs, 1u);
  EXPECT_NEAR(*r.angle_error_mean_deg, 0.0, 1e-6);
  // Machine region 2 takes one column of wall 1 too: still a correct detection at T = 0.8, but its
  // fitted plane tilts, which the angle metric must show.
  const Labels ms = Image(w, h, [w](auto u, auto) { return u < w / 2 - 1 ? 1u : 2u; });
  r = CompareSegmentations(ms, gt, &cloud);
  EXPECT_EQ(r.correct, 2u);
  ASSERT_EQ(r.angle_pairs, 1u);
  EXPECT_GT(*r.angle_error_mean_deg, 1.0);
}

TEST(SegComp, BadArgumentsThrow) {
  EXPECT_THROW(CompareSegmentations({1, 2}, {1}, nullptr), std::invalid_argument);
  SegCompConfig c;
  c.tolerance = 0.5;
  EXPECT_THROW(CompareSegmentations({1}, {1}, nullptr, c), std::invalid_argument);
  c.tolerance = std::nan("");
  EXPECT_THROW(CompareSegmentations({1}, {1}, nullptr, c), std::invalid_argument);
}

TEST(SegComp, EmptyInputIsNotAnError) {
  const SegCompResult r = CompareSegmentations({}, {}, nullptr);
  EXPECT_EQ(r.truth_regions, 0u);
  EXPECT_EQ(r.correct, 0u);
}

}  // namespace
}  // namespace facet::evaluation
