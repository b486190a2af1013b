// MergeRegionPairs (detail/merge.hpp) against the plain rule it implements: every pair ranked by
// its union's λ1 (or the det / (tr/2)² bound where that is at least ε), then best first: roots
// found, union fitted, both parts within ε of the union's plane (noise-aware: and like their own
// plane). Its shortcuts (pairs skipped as ranked, Newton bounds for unions that grew) must give the
// same labels and moments bit for bit.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "detail/merge.hpp"
#include "detail/region_grower.hpp"

namespace facet {
namespace {

// The rule as it read before the shortcuts (2026-12-14, main 9eebea1), written out plainly.
void ReferenceMerge(std::vector<std::uint32_t>& labels, std::vector<PlaneAccumulator>& regions,
                    const detail::GrowRule& rule, const std::vector<std::uint64_t>& pairs) {
  auto epsilon_of = [&](const PlaneAccumulator& m) {
    if (!rule.noise_aware) return rule.epsilon;
    const double s = rule.noise.Sigma((m.Centroid() - rule.sensor).norm());
    return rule.k_epsilon_sq * s * s;
  };
  auto bound_of = [](const Eigen::Matrix3d& c) {
    const double h = 0.5 * c.trace();
    return h > 0.0 ? c.determinant() / (h * h) : 0.0;
  };
  auto lambda1 = [](const Eigen::Matrix3d& c) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(c, Eigen::EigenvaluesOnly);
    return es.eigenvalues()(0);
  };
  auto like_own = [&](const PlaneAccumulator& part, const Plane& plane) {
    const double s = rule.noise.Sigma((part.Centroid() - rule.sensor).norm());
    const double excess = detail::MeanSquaredDistance(part, plane) - lambda1(part.Covariance());
    return excess <= std::max(16.27 / static_cast<double>(part.count()), 0.25) * s * s;
  };
  std::vector<std::pair<double, std::uint64_t>> ranked;
  for (std::uint64_t p : pairs) {
    PlaneAccumulator m = regions[(p >> 32) - 1];
    m += regions[(p & 0xFFFFFFFFu) - 1];
    const double bound = bound_of(m.Covariance());
    ranked.emplace_back(bound >= epsilon_of(m) ? bound : lambda1(m.Covariance()), p);
  }
  std::sort(ranked.begin(), ranked.end());
  std::vector<std::uint32_t> root(regions.size() + 1);
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x];
    return x;
  };
  for (const auto& [hint, p] : ranked) {
    const std::uint32_t a = find(static_cast<std::uint32_t>(p >> 32));
    const std::uint32_t b = find(static_cast<std::uint32_t>(p & 0xFFFFFFFFu));
    if (a == b) continue;
    PlaneAccumulator m = regions[a - 1];
    m += regions[b - 1];
    const double epsilon = epsilon_of(m);
    if (bound_of(m.Covariance()) >= epsilon) continue;
    const PlaneFit fit = m.Fit();
    if (!fit.valid || !(detail::MeanSquaredDistance(regions[a - 1], fit.plane) < epsilon) ||
        !(detail::MeanSquaredDistance(regions[b - 1], fit.plane) < epsilon))
      continue;
    if (rule.noise_aware && !(like_own(regions[a - 1], fit.plane) && like_own(regions[b - 1], fit.plane)))
      continue;
    regions[a - 1] = m;
    root[b] = a;
  }
  std::vector<std::uint32_t> new_id(regions.size() + 1, 0);
  std::vector<PlaneAccumulator> kept;
  for (std::uint32_t k = 1; k <= regions.size(); ++k)
    if (find(k) == k) {
      kept.push_back(regions[k - 1]);
      new_id[k] = static_cast<std::uint32_t>(kept.size());
    }
  for (auto& l : labels)
    if (l != 0 && l != detail::kInvalidLabel) l = new_id[find(l)];
  regions = kept;
}

// Fragments (regions of 20..200 points) of a few planes 2–4 m away, each near its plane with
// 3 mm noise, some tilted or offset by 1–10 cm (near misses of ε) and some curved; one label per
// fragment point. Pairs: all (a, b), a < b, ascending.
struct Fragments {
  std::vector<PlaneAccumulator> regions;
  std::vector<std::uint32_t> labels;
  std::vector<std::uint64_t> pairs;
};
Fragments MakeFragments(std::uint32_t seed, std::uint32_t count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.003);
  const Eigen::Vector3d normals[3] = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0.2).normalized(),
                                      Eigen::Vector3d(0, 1, 0.1).normalized()};
  const double offsets[3] = {-3.0, 2.0, 2.5};
  Fragments f;
  for (std::uint32_t k = 0; k < count; ++k) {
    const auto plane = static_cast<std::uint32_t>(rng() % 3);
    const Eigen::Vector3d n = normals[plane];
    const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    const Eigen::Vector3d centre = -offsets[plane] * n + 1.5 * unit(rng) * e1 + 1.5 * unit(rng) * e2;
    const double shift = rng() % 3 == 0 ? 0.01 + 0.09 * (0.5 + 0.5 * unit(rng)) : 0.0;
    const double tilt = rng() % 4 == 0 ? 0.1 * unit(rng) : 0.0;
    const double bend = rng() % 5 == 0 ? 0.2 * unit(rng) : 0.0;
    const double size = 0.1 + 0.4 * (0.5 + 0.5 * unit(rng));
    PlaneAccumulator m(centre);
    const auto points = static_cast<std::uint32_t>(20 + rng() % 181);
    for (std::uint32_t i = 0; i < points; ++i) {
      const double s = size * unit(rng), t = size * unit(rng);
      const double h = shift + tilt * s + bend * (s * s + t * t) + noise(rng);
      m.Add(centre + s * e1 + t * e2 + h * n);
      f.labels.push_back(k + 1);
    }
    f.regions.push_back(m);
  }
  f.labels.push_back(0);
  f.labels.push_back(detail::kInvalidLabel);
  for (std::uint64_t a = 1; a <= count; ++a)
    for (std::uint64_t b = a + 1; b <= count; ++b) f.pairs.push_back(a << 32 | b);
  return f;
}

void ExpectSameAsReference(bool noise_aware) {
  GrowThresholds t;
  t.noise_aware = noise_aware;
  const detail::GrowRule rule = detail::GrowRule::From(t, false, Eigen::Vector3d::Zero());
  std::size_t merged = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    const Fragments f = MakeFragments(seed, 40);
    std::vector<std::uint32_t> labels = f.labels, want_labels = f.labels;
    std::vector<PlaneAccumulator> regions = f.regions, want_regions = f.regions;
    detail::MergeScratch scratch;
    detail::MergeRegionPairs(labels, regions, rule, f.pairs, scratch);
    ReferenceMerge(want_labels, want_regions, rule, f.pairs);
    EXPECT_EQ(labels, want_labels) << "seed " << seed;
    ASSERT_EQ(regions.size(), want_regions.size()) << "seed " << seed;
    for (std::size_t k = 0; k < regions.size(); ++k) {
      EXPECT_EQ(regions[k].count(), want_regions[k].count()) << "seed " << seed << " region " << k;
      EXPECT_EQ(regions[k].Centroid(), want_regions[k].Centroid()) << "seed " << seed << " region " << k;
      EXPECT_EQ(regions[k].Covariance(), want_regions[k].Covariance()) << "seed " << seed << " region " << k;
    }
    merged += f.regions.size() - regions.size();
  }
  EXPECT_GT(merged, 12u * 10u) << "the scenes must merge fragments (grown unions re-examined)";
}

TEST(MergeRegionPairs, MatchesThePlainRuleInFixedMode) { ExpectSameAsReference(false); }
TEST(MergeRegionPairs, MatchesThePlainRuleInNoiseAwareMode) { ExpectSameAsReference(true); }

}  // namespace
}  // namespace facet
