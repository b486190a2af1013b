// Refinement pieces on hand-made point sets: merging, constraints, status, axis alignment.
#include <gtest/gtest.h>

#include <random>

#include "facet/semantic/refine.hpp"

namespace facet::semantic {
namespace {

constexpr std::size_t kWall = 0, kFloor = 1, kWildcard = 4;

// A noisy planar patch: centre c, spanned by u and v (half sizes hu, hv), normal noise σ.
std::vector<Eigen::Vector3d> Patch(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                   double hu, double hv, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, sigma);
  const Eigen::Vector3d n = u.cross(v).normalized();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(c + hu * uni(rng) * u + hv * uni(rng) * v + gauss(rng) * n);
  return pts;
}

ModelPlane Describe(const std::vector<Eigen::Vector3d>& pts, std::size_t label, std::size_t id) {
  ModelPlane p = DescribeModelPlane(pts, label, Plane{});
  p.members = {id};
  return p;
}

TEST(Refine, MergesNeighboursWithTheSameLabelOnly) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  std::vector<ModelPlane> planes = {Describe(Patch({1, 0, 0}, X, Y, 1, 1, 0.005, 1), kFloor, 0),
                                    Describe(Patch({3.2, 0, 0.02}, X, Y, 1, 1, 0.005, 2), kFloor, 1),   // beside it
                                    Describe(Patch({9, 0, 0}, X, Y, 1, 1, 0.005, 3), kFloor, 2),        // far away
                                    Describe(Patch({1, 2.5, 0}, X, Y, 1, 1, 0.005, 4), kWildcard, 3),   // nofeature
                                    Describe(Patch({0, 0, 1.3}, Y, Z, 1, 1.3, 0.005, 5), kWall, 4)};
  const std::vector<ModelPlane> merged = MergeSameLabel(planes, {}, kWildcard);
  ASSERT_EQ(merged.size(), 4u);
  std::size_t with_two = 0;
  for (const ModelPlane& p : merged) {
    if (p.members.size() == 2) {
      ++with_two;
      EXPECT_EQ(p.points, 4000u);
      EXPECT_EQ(p.label, kFloor);
      EXPECT_NEAR(std::abs(p.plane.normal.z()), 1.0, 1e-3);
    }
  }
  EXPECT_EQ(with_two, 1u);
}

TEST(Refine, StatusesAndConstraints) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  RefineConfig c;
  c.wildcard_id = kWildcard;
  EXPECT_EQ(RefineModel({Describe(Patch({0, 0, 0}, X, Y, 1, 1, 0.01, 1), kWildcard, 0)}, c).status,
            RefineStatus::kNothingToRefine);
  EXPECT_EQ(RefineModel({Describe(Patch({0, 0, 0}, X, Y, 1, 1, 0.01, 1), kFloor, 0)}, c).status,
            RefineStatus::kNoConstraints);
  // A floor and a wall tilted 2° from orthogonal: one constraint, enforced.
  const Eigen::Vector3d tilted = (Z + std::tan(2.0 * 3.14159265358979 / 180) * X).normalized();
  const RefineResult r = RefineModel({Describe(Patch({0, 0, 0}, X, Y, 2, 2, 0.005, 1), kFloor, 0),
                                      Describe(Patch({2, 0, 1.3}, Y, tilted, 2, 1.3, 0.005, 2), kWall, 1)},
                                     c);
  ASSERT_EQ(r.status, RefineStatus::kOk);
  ASSERT_EQ(r.constraints.size(), 1u);
  EXPECT_EQ(r.constraints[0].kind, Relation::kOrthogonal);
  EXPECT_NEAR(r.max_violation_before_deg, 2.0, 0.2);
  EXPECT_LT(r.max_violation_after_deg, 0.05);
  c.max_evaluations = 0;
  EXPECT_THROW(RefineModel({}, c), std::invalid_argument);
}

TEST(Refine, AxisAlignmentTurnsTheFloorUp) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix() *
                               Eigen::AngleAxisd(0.3, Z).toRotationMatrix();
  std::vector<ModelPlane> planes = {Describe(Patch({0, 0, 0}, X, Y, 2, 2, 0.001, 1), kFloor, 0),
                                    Describe(Patch({2, 0, 1.3}, Y, Z, 2, 1.3, 0.001, 2), kWall, 1)};
  planes = Rotate(planes, tilt);
  const Eigen::Matrix3d R = AxisAlignment(planes, Z, 10.0, kWildcard);
  const std::vector<ModelPlane> aligned = Rotate(planes, R);
  EXPECT_NEAR(std::abs(aligned[0].plane.normal.z()), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(aligned[1].plane.normal.x()), 1.0, 1e-6);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  // Without a vertical plane: identity.
  EXPECT_TRUE(AxisAlignment({planes[0]}, Z, 10.0, kWildcard).isIdentity());
}

}  // namespace
}  // namespace facet::semantic

#include "refine_energy.hpp"

namespace facet::semantic {
namespace {

// Ceres' analytic Jacobians against central differences, and Σ r² = E.
TEST(Refine, AnalyticJacobiansMatchNumericalOnes) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const std::vector<ModelPlane> planes = {Describe(Patch({0, 0, 0}, X, Y, 2, 2, 0.01, 1), kFloor, 0),
                                          Describe(Patch({2, 0, 1.3}, Y, Z, 2, 1.3, 0.01, 2), kWall, 1),
                                          Describe(Patch({-2, 0, 1.3}, Y, Z, 2, 1.3, 0.01, 3), kWall, 2)};
  const std::vector<PlaneConstraint> constraints = {{0, 1, Relation::kOrthogonal}, {1, 2, Relation::kParallel}};
  const detail::EnergyModel model(planes, constraints, 100.0, kWildcard);
  std::vector<double> x = {0.01, -0.02, 0.003, 0.2, 0.1, -0.01, -0.05, 0.3, 0.02};
  const detail::LeastSquares ls = detail::EvaluateLeastSquares(model, x);
  EXPECT_NEAR(ls.residuals.squaredNorm(), model.Energy(x.data()), 1e-9 * model.Energy(x.data()));
  const double h = 1e-6;
  for (std::size_t c = 0; c < x.size(); ++c) {
    std::vector<double> plus = x, minus = x;
    plus[c] += h;
    minus[c] -= h;
    const Eigen::VectorXd numeric =
        (detail::EvaluateLeastSquares(model, plus).residuals - detail::EvaluateLeastSquares(model, minus).residuals) /
        (2 * h);
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    EXPECT_LT((ls.jacobian.col(static_cast<Eigen::Index>(c)) - numeric).cwiseAbs().maxCoeff(), 1e-5 * scale)
        << "parameter " << c;
  }
}

}  // namespace
}  // namespace facet::semantic
