#include "facet/scanmatch/loop_consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

namespace facet::scanmatch {
namespace {

/// A curving path of 1 m steps (turning 0.1 rad each) and its path lengths.
struct Path {
  std::vector<Pose2> poses;
  std::vector<double> travel;
};

Path CurvedPath(std::size_t n) {
  Path p;
  p.poses.push_back(Pose2(0, 0, 0));
  p.travel.push_back(0.0);
  for (std::size_t k = 1; k < n; ++k) {
    p.poses.push_back(p.poses.back() * Pose2(1.0, 0.0, 0.1));
    p.travel.push_back(p.travel.back() + 1.0);
  }
  return p;
}

// The propagated covariance of a chain equals the sample covariance of chains whose steps are
// drawn from the edge model (first order: small σ), forwards and backwards.
TEST(LoopConsistency, ChainCovarianceMatchesSampledChains) {
  const Path path = CurvedPath(21);
  const EdgeNoise noise{0.02, 0.01, 0.05, 0.02, 0.01};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  for (const bool backwards : {false, true}) {
    const UncertainPose2 chain =
        backwards ? ChainBetween(path.poses, path.travel, 20, 0, noise) : ChainBetween(path.poses, path.travel, 0, 20, noise);
    Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
    const int draws = 4000;
    for (int d = 0; d < draws; ++d) {
      Pose2 T;
      for (std::size_t k = 0; k < 20; ++k) {
        const Pose2 step = path.poses[k].Inverse() * path.poses[k + 1];
        T = T * Pose2(step.x + noise.sigma_m * n01(rng), step.y + noise.sigma_m * n01(rng),
                      step.theta + noise.sigma_rad * n01(rng));
      }
      if (backwards) T = T.Inverse();
      const Eigen::Vector3d e(T.x - chain.T.x, T.y - chain.T.y, WrapAngle(T.theta - chain.T.theta));
      sample += e * e.transpose() / draws;
    }
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(std::sqrt(sample(r, r)), std::sqrt(chain.covariance(r, r)), 0.06 * std::sqrt(chain.covariance(r, r)))
          << "backwards " << backwards << " row " << r;
    // The heading error's lever: position errors far larger than the 20 steps' own √20 · 2 cm.
    EXPECT_GT(std::sqrt(chain.covariance(0, 0) + chain.covariance(1, 1)), 5.0 * 0.02 * std::sqrt(20.0));
  }
}

TEST(LoopConsistency, ComposeWithInverseIsIdentity) {
  UncertainPose2 a{Pose2(1.0, -2.0, 0.7), Eigen::Matrix3d::Identity() * 1e-4};
  const UncertainPose2 id = Compose(a, Invert(a));
  EXPECT_NEAR(id.T.x, 0.0, 1e-12);
  EXPECT_NEAR(id.T.y, 0.0, 1e-12);
  EXPECT_NEAR(id.T.theta, 0.0, 1e-12);
}

// Two closures measured from the true poses agree; one slid 1 m along the corridor (a door
// spacing) disagrees with its neighbour far beyond the 99.9 % gate, a 5 cm error does not.
TEST(LoopConsistency, SlidClosureDisagreesWithItsNeighbour) {
  const Path path = CurvedPath(60);  // a closed-ish curve: scans 0..59, 1 m apart
  const EdgeNoise noise;
  auto measured = [&](std::size_t j, std::size_t i, double slide_m) {
    return ClosureMeasurement{j, i, path.poses[j].Inverse() * path.poses[i] * Pose2(slide_m, 0.0, 0.0)};
  };
  const double gate = 16.27;
  EXPECT_LT(PairDisagreementChi2(measured(3, 50, 0.0), measured(6, 54, 0.0), path.poses, path.travel, noise), 1e-9);
  EXPECT_LT(PairDisagreementChi2(measured(3, 50, 0.0), measured(6, 54, 0.05), path.poses, path.travel, noise), gate);
  EXPECT_GT(PairDisagreementChi2(measured(3, 50, 0.0), measured(6, 54, 1.0), path.poses, path.travel, noise), gate);
  EXPECT_GT(PairDisagreementChi2(measured(3, 50, 1.0), measured(6, 54, 0.0), path.poses, path.travel, noise), gate);
  // Crossing order (the second revisit runs the other way along the first lap) is handled too.
  EXPECT_LT(PairDisagreementChi2(measured(6, 50, 0.0), measured(3, 54, 0.0), path.poses, path.travel, noise), 1e-9);
  EXPECT_GT(PairDisagreementChi2(measured(6, 50, 0.0), measured(3, 54, 1.0), path.poses, path.travel, noise), gate);
}

}  // namespace
}  // namespace facet::scanmatch
