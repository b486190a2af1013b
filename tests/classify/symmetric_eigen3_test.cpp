// The closed-form 3×3 eigen solve of the scale selection's iterations (src/classify/detail/
// symmetric_eigen3.hpp) against Eigen's iterative SelfAdjointEigenSolver (QL, backward stable: its
// eigenvalues are within a few eps·‖A‖ of the exact ones). Tolerances come from the conditioning
// of the trigonometric solution, not from observed errors: the characteristic cubic's coefficients
// carry rounding of eps·‖A‖³, its derivative at a root is ∏(λi − λj) ≈ gap·‖A‖, so a root moves by
// eps·‖A‖·(‖A‖/gap), and by at most √eps·‖A‖ at a double root (the square root of a perturbation
// of a double root). An eigenvector tilts by (eigenvalue error + eps·‖A‖) / gap (Davis–Kahan).
#include "../../src/classify/detail/symmetric_eigen3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace facet::classify {
namespace {

using detail::Symmetric3;
using detail::SymmetricEigenvalues;
using detail::SymmetricEigenvector;

constexpr double kEps = std::numeric_limits<double>::epsilon();
/// Slack on the first-order bounds above (the constants of the rounding sums and of the reference).
constexpr double kSlack = 64.0;

Symmetric3 Upper(const Eigen::Matrix3d& m) { return {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)}; }

Eigen::Matrix3d Full(const Symmetric3& a) {
  Eigen::Matrix3d m;
  m << a.xx, a.xy, a.xz, a.xy, a.yy, a.yz, a.xz, a.yz, a.zz;
  return m;
}

Eigen::Matrix3d WithEigenvalues(const Eigen::Vector3d& lambda, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return r * lambda.asDiagonal() * r.transpose();
}

/// Checks values and the smallest eigenvalue's vector of `m` against the reference.
void ExpectMatches(const Eigen::Matrix3d& m, const char* what) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ref(m);  // iterative, ascending
  const Eigen::Vector3d want = ref.eigenvalues();
  const Symmetric3 a = Upper(m);
  const Eigen::Vector3d got = SymmetricEigenvalues(a);
  const double norm = std::max(std::abs(want(0)), std::abs(want(2)));  // ‖A‖₂
  ASSERT_TRUE(got(0) <= got(1) && got(1) <= got(2)) << what << ": not ascending " << got.transpose();
  for (int i = 0; i < 3; ++i) {
    double gap = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 3; ++j)
      if (j != i) gap = std::min(gap, std::abs(want(i) - want(j)));
    const double condition = std::min(norm / std::max(gap, 1e-300), 1.0 / std::sqrt(kEps));
    const double tol = kSlack * kEps * norm * std::max(1.0, condition);
    EXPECT_NEAR(got(i), want(i), tol)
        << what << ": eigenvalue " << i << " of " << want.transpose() << ", condition " << condition;
  }
  const Eigen::Vector3d v = SymmetricEigenvector(a, got(0));
  EXPECT_NEAR(v.norm(), 1.0, 8 * kEps) << what;
  // Residual ‖A v − λ1 v‖: λ1's error plus rounding, whatever the gap (a double λ1 has a plane of
  // answers).
  const double gap1 = want(1) - want(0);
  const double lambda_tol =
      kSlack * kEps * norm * std::max(1.0, std::min(norm / std::max(gap1, 1e-300), 1.0 / std::sqrt(kEps)));
  // A vector's residual grows with its tilt times the gap; the tilt is (λ error + eps‖A‖)/gap.
  EXPECT_LE((m * v - want(0) * v).norm(), 2.0 * lambda_tol + kSlack * kEps * norm) << what;
  if (gap1 > 1e-3 * norm) {
    const Eigen::Vector3d u = ref.eigenvectors().col(0);
    const double angle = std::atan2(v.cross(u).norm(), std::abs(v.dot(u)));  // accurate near 0, unlike acos
    EXPECT_LE(angle, (lambda_tol + kSlack * kEps * norm) / gap1) << what;
  }
}

TEST(SymmetricEigen3, RandomMatricesMatchEigensIterativeSolver) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 2000; ++t) {
    Eigen::Matrix3d m;
    m << u(rng), u(rng), u(rng), 0, u(rng), u(rng), 0, 0, u(rng);
    m = m.selfadjointView<Eigen::Upper>();
    ExpectMatches(m, "random");
  }
}

TEST(SymmetricEigen3, PlanarCollinearAndSpreadCovariancesOfEveryScale) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double scale : {1e-150, 1e-20, 1e-6, 1.0, 1e6, 1e20, 1e150}) {
    for (int t = 0; t < 200; ++t) {
      const double l3 = scale * (0.5 + u(rng));
      // a plane of noise σ² = 1e-6 · λ3, a strip, an isotropic blob, and ratios across 12 decades
      ExpectMatches(WithEigenvalues({1e-6 * l3 * u(rng), 0.3 * l3 * u(rng), l3}, rng), "plane");
      ExpectMatches(WithEigenvalues({1e-12 * l3 * u(rng), 1e-9 * l3, l3}, rng), "strip");
      ExpectMatches(WithEigenvalues({0.9 * l3, (0.9 + 0.1 * u(rng)) * l3, l3}, rng), "blob");
      ExpectMatches(
          WithEigenvalues({std::pow(10.0, -12 * u(rng)) * l3, std::pow(10.0, -6 * u(rng)) * l3, l3}, rng),
          "decades");
    }
  }
}

TEST(SymmetricEigen3, RepeatedAndDegenerateEigenvalues) {
  std::mt19937 rng(13);
  for (int t = 0; t < 300; ++t) {
    ExpectMatches(WithEigenvalues({1.0, 1.0, 3.0}, rng), "double smallest");
    ExpectMatches(WithEigenvalues({1.0, 3.0, 3.0}, rng), "double largest");
    ExpectMatches(WithEigenvalues({2.0, 2.0, 2.0 + 1e-9}, rng), "nearly triple");
    ExpectMatches(WithEigenvalues({1.0, 1.0 + 1e-9, 4.0}, rng), "nearly double");
    ExpectMatches(WithEigenvalues({0.0, 0.0, 5.0}, rng), "rank 1 (collinear points)");
    ExpectMatches(WithEigenvalues({0.0, 2.0, 5.0}, rng), "rank 2 (coplanar points)");
    ExpectMatches(WithEigenvalues({-1.0, 0.0, 1.0}, rng), "indefinite");
  }
  // exact multiples of I and the zero matrix: every vector is an eigenvector
  for (double s : {0.0, 1e-300, 2.5, 1e300}) {
    const Eigen::Vector3d l = SymmetricEigenvalues(Upper(s * Eigen::Matrix3d::Identity()));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(l(i), s, 4 * kEps * s);
    EXPECT_NEAR(SymmetricEigenvector(Upper(s * Eigen::Matrix3d::Identity()), s).norm(), 1.0, 4 * kEps);
  }
  // diagonal: exact
  const Symmetric3 d{3.0, 0, 0, 1.0, 0, 2.0};
  EXPECT_EQ(SymmetricEigenvalues(d)(0), 1.0);
  EXPECT_NEAR(std::abs(SymmetricEigenvector(d, 1.0).y()), 1.0, 4 * kEps);
  // NaN in, NaN out (the caller's collinearity test then fails, as for Eigen's solver)
  EXPECT_TRUE(SymmetricEigenvalues({std::nan(""), 0, 0, 1, 0, 1}).hasNaN());
}

TEST(SymmetricEigen3, CovarianceOfAPatchAtUtmCoordinatesAboutItsQuery) {
  // What the scale selection solves: the covariance of a noisy 10 cm patch far from the origin,
  // from sums about the query point (the module's prefix sums), not about the cloud's origin.
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const Eigen::Vector3d offset(512345.0, 4123456.0, 250.0);
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d normal = Eigen::Vector3d(u(rng), u(rng), 1.0).normalized();
    const Eigen::Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
    const Eigen::Vector3d query = offset + 0.01 * e1;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
    const int n = 30;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = offset + u(rng) * e1 + u(rng) * e2 + noise(rng) * normal;
      const Eigen::Vector3d q = p - query;
      sum += q;
      sq += q * q.transpose();
    }
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Matrix3d cov = sq / n - mean * mean.transpose();
    ExpectMatches(cov, "UTM patch");
    const Eigen::Vector3d v = SymmetricEigenvector(Upper(cov), SymmetricEigenvalues(Upper(cov))(0));
    EXPECT_GT(std::abs(v.dot(normal)), std::cos(0.2)) << "the normal of a noisy plane";
  }
}

TEST(SymmetricEigen3, FullReconstructsTheMatrix) {
  const Symmetric3 a{1, 2, 3, 4, 5, 6};
  const Eigen::Matrix3d m = Full(a);
  EXPECT_EQ(m, m.transpose());
  EXPECT_NEAR(SymmetricEigenvalues(a).sum(), m.trace(), 16 * kEps * 11);
}

}  // namespace
}  // namespace facet::classify
