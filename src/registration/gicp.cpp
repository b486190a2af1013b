#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "facet/core/plane_accumulator.hpp"
#include "facet/registration/normals.hpp"
#include "gicp_steps.hpp"
#include "pose_cycle.hpp"
#include "robust.hpp"

namespace facet::registration {

PlaneCovariances EstimatePlaneCovariances(const PointCloud& cloud, const search::KdTree& tree, std::size_t k,
                                          double epsilon) {
  if (k < 3 || k > 64)
    throw std::invalid_argument("EstimatePlaneCovariances: k must be in 3..64, got " + std::to_string(k));
  if (!(epsilon > 0.0 && epsilon < 1.0))
    throw std::invalid_argument("EstimatePlaneCovariances: epsilon must be in (0, 1), got " +
                                std::to_string(epsilon));
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  PlaneCovariances out;
  out.covariances.assign(cloud.size(), Eigen::Matrix3d::Constant(kNaN));
  out.normals.assign(cloud.size(), Eigen::Vector3f::Constant(static_cast<float>(kNaN)));
  // Segal et al. §III.B: the k-NN covariance's eigenbasis V with its eigenvalues replaced by
  // (ε, 1, 1), smallest first: each point is taken as a sample of a locally flat surface.
  const Eigen::Vector3d shape(epsilon, 1.0, 1.0);
  ForEachLocalPlaneFit(cloud, tree, k, [&](std::size_t i, const PlaneFit& fit) {
    out.covariances[i] = fit.eigenvectors * shape.asDiagonal() * fit.eigenvectors.transpose();
    out.normals[i] = fit.eigenvectors.col(0).cast<float>();
  });
  return out;
}

namespace detail {

GicpCloud MakeGicpCloud(const std::vector<Eigen::Vector3d>& points, const IcpConfig& config) {
  GicpCloud c;
  c.points.points.reserve(points.size());
  for (const Eigen::Vector3d& p : points) c.points.points.push_back(p.cast<float>());
  c.points.width = static_cast<std::uint32_t>(c.points.points.size());
  c.tree = std::make_unique<search::KdTree>(c.points);
  c.planes = EstimatePlaneCovariances(c.points, *c.tree, config.normal_neighbors, config.gicp_epsilon);
  return c;
}

double AccumulateGicp(const Eigen::Vector3d& p_world, const Eigen::Vector3d& q, const Eigen::Matrix3d& M,
                      double w, Eigen::Matrix<double, 6, 6>& H, Eigen::Matrix<double, 6, 1>& g) {
  const Eigen::Vector3d r = p_world - q;
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() << 0.0, p_world.z(), -p_world.y(),  // −[p]×: ∂(ω × p)/∂ω
      -p_world.z(), 0.0, p_world.x(),                 //
      p_world.y(), -p_world.x(), 0.0;
  J.rightCols<3>().setIdentity();
  const Eigen::Matrix<double, 6, 3> JtM = J.transpose() * M;
  H.noalias() += w * JtM * J;
  g.noalias() += w * JtM * r;
  return r.dot(M * r);
}

}  // namespace detail

namespace {

constexpr double kGicpPi = 3.14159265358979323846;
constexpr double kGicpMaxRotationStep = 10.0 * kGicpPi / 180.0;  ///< [rad] per step, as point to plane
constexpr std::size_t kGicpCycle = 4;                            ///< poses remembered by the cycle test

struct GicpMatch {
  std::uint32_t target = 0;
  Eigen::Vector3d p, p_world;
  Eigen::Matrix3d information;  ///< (C_q + R C_p Rᵀ)⁻¹
};

}  // namespace

namespace detail {

GicpOutcome IterateGicp(const GicpCloud& target, const GicpCloud& source, const Pose3& initial,
                        const IcpConfig& config) {
  GicpOutcome o;
  Pose3 T = initial;
  double limit = config.max_correspondence_m;
  std::vector<search::Neighbor> nn;
  std::vector<GicpMatch> matches;
  std::vector<double> plane_residuals, distances;
  detail::PoseCycle recent(kGicpCycle);
  const std::size_t n_source = source.points.size();
  for (std::size_t it = 0; it < config.max_iterations; ++it) {
    o.iterations = it + 1;
    matches.clear();
    o.pairs.clear();
    const Eigen::Matrix3d R = T.rotation.toRotationMatrix();
    const double limit_sq = limit * limit;
    for (std::size_t i = 0; i < n_source; ++i) {
      const Eigen::Matrix3d& Cp = source.planes.covariances[i];
      if (!std::isfinite(Cp(0, 0))) continue;
      const Eigen::Vector3d p = source.points.points[i].cast<double>();
      const Eigen::Vector3d pw = R * p + T.translation;
      target.tree->Nearest(pw.cast<float>(), 1, nn);
      if (nn.empty() || !(static_cast<double>(nn[0].squared_distance) <= limit_sq)) continue;
      const Eigen::Matrix3d& Cq = target.planes.covariances[nn[0].index];
      if (!std::isfinite(Cq(0, 0))) continue;
      // Segal et al. eq. 2: the pair's information is the inverse of C_q + R C_p Rᵀ (>= 2ε I).
      const Eigen::Matrix3d C = Cq + R * Cp * R.transpose();
      matches.push_back({nn[0].index, p, pw, C.inverse()});
    }
    o.active_points = n_source;
    o.inliers = matches.size();
    o.overlap = n_source > 0 ? static_cast<double>(matches.size()) / static_cast<double>(n_source) : 0.0;
    o.limit_m = limit;
    plane_residuals.clear();
    distances.clear();
    for (const GicpMatch& m : matches) {
      const Eigen::Vector3d q = target.points.points[m.target].cast<double>();
      const Eigen::Vector3f& n = target.planes.normals[m.target];
      const double d = (m.p_world - q).norm();
      distances.push_back(d);
      plane_residuals.push_back(n.cast<double>().dot(m.p_world - q));
      o.pairs.push_back({m.p, m.p_world, q, n, d});
    }
    if (matches.size() < 6 || o.overlap < config.min_overlap) {
      o.lost = true;
      break;
    }
    // The kernel acts on the residual along the target's normal, in metres, so kernel_scale_m
    // means what it means for point to plane (0: 1.345 / 4.685 × 1.4826 · median |r|).
    double k = config.kernel_scale_m;
    if (k == 0.0) {
      std::vector<double> abs_r(plane_residuals.size());
      for (std::size_t i = 0; i < plane_residuals.size(); ++i) abs_r[i] = std::abs(plane_residuals[i]);
      k = detail::AutoKernelScale(config.kernel, detail::MedianInPlace(abs_r));
    }
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    double sq = 0.0;
    for (std::size_t i = 0; i < matches.size(); ++i) {
      const double w = detail::KernelWeight(config.kernel, plane_residuals[i], k);
      sq += plane_residuals[i] * plane_residuals[i];
      if (w > 0.0)
        AccumulateGicp(matches[i].p_world, target.points.points[matches[i].target].cast<double>(),
                       matches[i].information, w, H, g);
    }
    o.rmse_m = std::sqrt(sq / static_cast<double>(matches.size()));
    Eigen::Matrix<double, 6, 1> x = H.ldlt().solve(-g);
    if (!x.allFinite()) break;  // singular: the conditioning test reports it
    // Trust region, as point to plane: at most 10° and the distance limit per step.
    x *= std::min({1.0, kGicpMaxRotationStep / std::max(x.head<3>().norm(), 1e-300),
                   limit / std::max(x.tail<3>().norm(), 1e-300)});
    const Eigen::Vector3d w = x.head<3>();
    const double angle = w.norm();
    const Eigen::Quaterniond dq = angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle))
                                              : Eigen::Quaterniond::Identity();
    const Pose3 next = Pose3(dq, x.tail<3>()) * T;
    // The partners cycle (detail::PoseCycle, as icp.cpp's voxel planes).
    const bool cycled = recent.Returns(next, config);
    recent.Push(T);
    const Pose3 step = next * T.Inverse();
    T = next;
    o.spread = detail::kMadToSigma * detail::MedianInPlace(distances);
    if (config.adaptive_limit)
      limit = std::clamp(config.adaptive_sigmas * o.spread,
                         std::max(config.min_correspondence_m, config.limit_shrink * limit), limit);
    const double moved = step.translation.norm(), turned = RotationAngleBetween(step, Pose3());
    if ((moved < config.translation_tolerance_m && turned < config.rotation_tolerance_rad) || cycled) {
      o.settled = true;
      break;
    }
  }
  o.T = T;
  return o;
}

}  // namespace detail
}  // namespace facet::registration
