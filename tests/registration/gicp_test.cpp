// Generalized ICP (IcpMetric::kPlaneToPlane): the covariances' shape, the Gauss–Newton terms against
// a numerical perturbation, the simulated room pair from perturbed starts (forward and inverse), and
// the statuses on degenerate, tiny, NaN and disjoint input.
#include "facet/registration/gicp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <limits>
#include <random>

#include "facet/registration/icp.hpp"
#include "gicp_steps.hpp"
#include "room_pair.hpp"
#include "sheet_cloud.hpp"

namespace facet::registration {
namespace {

IcpConfig GicpConfig() {
  IcpConfig c;
  c.metric = IcpMetric::kPlaneToPlane;
  return c;
}

void ExpectGicpNear(const IcpResult& r, const Pose3& truth, double max_m, double max_deg) {
  EXPECT_TRUE(r.converged) << ToString(r.status) << ": " << r.reason;
  EXPECT_LT(TranslationDistanceBetween(r.T_target_source, truth), max_m);
  EXPECT_LT(RotationAngleBetween(r.T_target_source, truth) * 180.0 / M_PI, max_deg);
}

TEST(Gicp, PlaneCovariancesHaveThePaperShape) {
  const PointCloud bump = SheetCloud(20, 0.05, false);
  const search::KdTree tree(bump);
  const double eps = 1e-3;
  const PlaneCovariances pc = EstimatePlaneCovariances(bump, tree, 20, eps);
  ASSERT_EQ(pc.covariances.size(), bump.size());
  for (std::size_t i = 0; i < bump.size(); ++i) {
    ASSERT_TRUE(pc.covariances[i].allFinite()) << i;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(pc.covariances[i]);
    EXPECT_NEAR(es.eigenvalues()(0), eps, 1e-9) << i;
    EXPECT_NEAR(es.eigenvalues()(1), 1.0, 1e-9) << i;
    EXPECT_NEAR(es.eigenvalues()(2), 1.0, 1e-9) << i;
    // The thin direction is the normal.
    EXPECT_NEAR(pc.normals[i].norm(), 1.0f, 1e-5f);
    EXPECT_NEAR((pc.covariances[i] * pc.normals[i].cast<double>()).norm(), eps, 1e-6) << i;
  }
  const PointCloud flat = SheetCloud(10, 0.05, true);
  const PlaneCovariances fc = EstimatePlaneCovariances(flat, search::KdTree(flat), 20, eps);
  for (const Eigen::Vector3f& n : fc.normals) EXPECT_NEAR(std::abs(n.z()), 1.0f, 1e-5f);

  PointCloud line;
  for (int i = 0; i < 30; ++i) line.points.emplace_back(0.01f * static_cast<float>(i), 0.0f, 1.0f);
  line.points.emplace_back(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  line.width = static_cast<std::uint32_t>(line.size());
  const PlaneCovariances lc = EstimatePlaneCovariances(line, search::KdTree(line), 20, eps);
  for (const Eigen::Matrix3d& c : lc.covariances)
    EXPECT_FALSE(c.allFinite()) << "collinear or NaN: undefined";

  EXPECT_THROW(EstimatePlaneCovariances(bump, tree, 2, eps), std::invalid_argument);
  EXPECT_THROW(EstimatePlaneCovariances(bump, tree, 20, 0.0), std::invalid_argument);
  EXPECT_THROW(EstimatePlaneCovariances(bump, tree, 20, 1.0), std::invalid_argument);
}

// g and H of one pair against central differences of r(ξ) = exp(ξ)·p − q, T ← Pose3(exp(ω), v)·T.
TEST(Gicp, GaussNewtonTermsMatchANumericalPerturbation) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector3d p(n(rng) * 3, n(rng) * 3, n(rng) * 3),
        q = p + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.1;
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = n(rng);
    const Eigen::Matrix3d M = A * A.transpose() + 0.1 * Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    const double w = 0.7;
    const double cost = detail::AccumulateGicp(p, q, M, w, H, g);
    EXPECT_NEAR(cost, (p - q).dot(M * (p - q)), 1e-12);
    auto residual = [&](const Eigen::Matrix<double, 6, 1>& xi) {
      const Eigen::Vector3d om = xi.head<3>();
      const double angle = om.norm();
      const Eigen::Quaterniond dq = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, om / angle))
                                              : Eigen::Quaterniond::Identity();
      return Eigen::Vector3d(Pose3(dq, xi.tail<3>()) * p - q);
    };
    Eigen::Matrix<double, 3, 6> J;
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
      e(j) = h;
      J.col(j) = (residual(e) - residual(-e)) / (2 * h);
    }
    const Eigen::Vector3d r0 = residual(Eigen::Matrix<double, 6, 1>::Zero());
    EXPECT_LT((g - w * J.transpose() * M * r0).norm(), 1e-6 * (1 + g.norm())) << trial;
    EXPECT_LT((H - w * J.transpose() * M * J).norm(), 1e-6 * (1 + H.norm())) << trial;
  }
}

TEST(Gicp, RoomPairFromPerturbedStartsForwardAndInverse) {
  const PairFixture f = RoomPair();
  ASSERT_GT(TranslationDistanceBetween(f.truth, Pose3()), 0.1) << "the frames must differ";
  for (const bool inverse : {false, true}) {
    const PointCloud& source = inverse ? f.target : f.source;
    const PointCloud& target = inverse ? f.source : f.target;
    const Pose3 truth = inverse ? f.truth.Inverse() : f.truth;
    int k = 0;
    for (const auto& [angle_deg, shift] :
         std::vector<std::pair<double, double>>{{0, 0}, {10, 0.2}, {20, 0.3}, {30, 0.5}}) {
      SCOPED_TRACE(std::string(inverse ? "inverse " : "forward ") + std::to_string(angle_deg) + " deg " +
                   std::to_string(shift) + " m");
      const Pose3 start = Perturbation(angle_deg * M_PI / 180.0, shift, 100 + k++) * truth;
      IcpConfig config = GicpConfig();
      config.max_iterations = 50;
      config.max_correspondence_m = std::max(0.5, 2.0 * shift + 0.05 * angle_deg);  // as Icp.RoomPair...
      ExpectGicpNear(AlignIcp(source, target, start, config), truth, 0.02, 0.5);
    }
  }
}

TEST(Gicp, DegenerateTinyNanAndDisjointInputGiveAStatus) {
  const IcpConfig config = GicpConfig();
  const PointCloud plane = SheetCloud(40, 0.05, true);
  const IcpResult p =
      AlignIcp(plane, plane, Pose3(Eigen::Quaterniond::Identity(), {0.02, 0.01, 0.0}), config);
  EXPECT_EQ(p.status, IcpStatus::kDegenerate) << p.reason;
  EXPECT_FALSE(p.converged);

  PointCloud line;
  for (int i = 0; i < 100; ++i) line.points.emplace_back(static_cast<float>(i) * 0.01f, 0.0f, 1.0f);
  line.width = 100;
  const IcpResult l = AlignIcp(line, line, Pose3(), config);
  EXPECT_EQ(l.status, IcpStatus::kDegenerate) << l.reason;
  EXPECT_FALSE(l.reason.empty());

  EXPECT_EQ(AlignIcp(PointCloud{}, line, Pose3(), config).status, IcpStatus::kTooFewPoints);
  PointCloud tiny;
  for (int i = 0; i < 4; ++i)
    tiny.points.emplace_back(static_cast<float>(i), static_cast<float>(i % 2), 1.0f);
  tiny.width = 4;
  EXPECT_EQ(AlignIcp(tiny, plane, Pose3(), config).status, IcpStatus::kTooFewPoints);
  PointCloud all_nan = plane;
  for (auto& q : all_nan.points) q = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(AlignIcp(all_nan, plane, Pose3(), config).status, IcpStatus::kTooFewPoints);
  EXPECT_EQ(AlignIcp(plane, all_nan, Pose3(), config).status, IcpStatus::kTooFewPoints);

  const PointCloud surface = SheetCloud(30, 0.05, false);
  PointCloud far = surface;
  for (auto& q : far.points) q.x() += 50.0f;
  EXPECT_EQ(AlignIcp(far, surface, Pose3(), config).status, IcpStatus::kNoOverlap);

  PointCloud with_nan = surface;
  with_nan.points[7] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const IcpResult n =
      AlignIcp(with_nan, surface, Pose3(Eigen::Quaterniond::Identity(), {0.01, 0.0, 0.0}), config);
  EXPECT_TRUE(n.converged) << ToString(n.status) << ": " << n.reason;
  EXPECT_LT(n.T_target_source.translation.norm(), 1e-3);
}

TEST(Gicp, RejectsBadEpsilon) {
  for (const double eps : {0.0, -1e-3, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    IcpConfig c = GicpConfig();
    c.gicp_epsilon = eps;
    EXPECT_THROW(Validate(c), std::invalid_argument) << eps;
  }
  IcpConfig c = GicpConfig();
  c.gicp_epsilon = 0.0;
  try {
    Validate(c);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gicp_epsilon"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facet::registration
