#include "facet/scanmatch/scan_match.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace facet::scanmatch {

void Validate(const MatchConfig& config) {
  const auto fail = [](const char* field, double value, const char* rule) {
    throw std::invalid_argument(std::string("MatchConfig.") + field + " must be " + rule + ", got " +
                                std::to_string(value));
  };
  if (config.max_iterations < 1) fail("max_iterations", config.max_iterations, ">= 1");
  if (!(config.step_m > 0.0)) fail("step_m", config.step_m, "> 0");
  if (!(config.min_step_m > 0.0)) fail("min_step_m", config.min_step_m, "> 0");
  if (!(config.lambda >= 0.0)) fail("lambda", config.lambda, ">= 0");
  if (!(config.prior_sigma_m >= 0.0)) fail("prior_sigma_m", config.prior_sigma_m, ">= 0");
  if (!(config.prior_sigma_rad >= 0.0)) fail("prior_sigma_rad", config.prior_sigma_rad, ">= 0");
  if (!(config.shared_sigma_m >= 0.0)) fail("shared_sigma_m", config.shared_sigma_m, ">= 0");
  if (!(config.prior_levels_sigma >= 0.0)) fail("prior_levels_sigma", config.prior_levels_sigma, ">= 0");
}

double MeanScore(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points_robot,
                 const Pose2& T_world_robot) {
  if (points_robot.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& p : points_robot) sum += field.Value(T_world_robot * p);
  return sum / double(points_robot.size());
}

namespace {

constexpr double kMinResidualVariance = 1e-4;  // σ_r ≥ 0.01 (a perfect fit does not weigh infinitely)

/// The points' part of the cost at pose T: Σ F, its gradient, and the Gauss–Newton system of
/// the residuals r = 1 − F.
struct PointTerms {
  double score = 0.0;                                  // Σ F
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  // ∂ΣF/∂(x, y, θ)
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();         // Σ JᵀJ, J = ∂r/∂(x, y, θ) = −∂F/∂(x, y, θ)
  Eigen::Vector3d b = Eigen::Vector3d::Zero();         // −Σ Jᵀ r = Σ ∂F (1 − F)
  double cost = 0.0;                                   // Σ r²
};

template <bool kSubCell>
PointTerms LinearizeWith(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, const Pose2& T) {
  PointTerms t;
  const double c = std::cos(T.theta), s = std::sin(T.theta);
  // Sums of the upper triangle of JᵀJ and of the other terms, in scalars (no temporaries).
  double gx = 0, gy = 0, gt = 0, hxx = 0, hxy = 0, hxt = 0, hyy = 0, hyt = 0, htt = 0, bx = 0, by = 0, bt = 0;
  double score = 0, cost = 0;
  for (const auto& p : pts) {
    const double rx = c * p.x() - s * p.y(), ry = s * p.x() + c * p.y();
    double dfx, dfy;
    const double f = field.Lookup<kSubCell>(T.x + rx, T.y + ry, dfx, dfy);
    const double jt = dfy * rx - dfx * ry;  // ∂F/∂θ: ∂q/∂θ = (−ry, rx)
    const double r = 1.0 - f;
    score += f;
    cost += r * r;
    gx += dfx;
    gy += dfy;
    gt += jt;
    hxx += dfx * dfx;
    hxy += dfx * dfy;
    hxt += dfx * jt;
    hyy += dfy * dfy;
    hyt += dfy * jt;
    htt += jt * jt;
    bx += dfx * r;
    by += dfy * r;
    bt += jt * r;
  }
  t.score = score;
  t.cost = cost;
  t.gradient = {gx, gy, gt};
  t.H << hxx, hxy, hxt, hxy, hyy, hyt, hxt, hyt, htt;
  t.b = {bx, by, bt};
  return t;
}

PointTerms Linearize(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, const Pose2& T) {
  return field.sub_cell() ? LinearizeWith<true>(field, pts, T) : LinearizeWith<false>(field, pts, T);
}

/// Points' weight from their cost Σ r²: (n_eff/n) / (σ_r² + n_eff σ_s²), σ_r² = Σ r²/(n − 3) the
/// residual variance, σ_s the shared error in residual units (it does not average down over the
/// n_eff independent points, so the weight of the whole scan stays below 1/σ_s²).
double PointWeight(double cost, double n, double independent_share, double shared_sigma) {
  const double variance = std::max(cost / std::max(n - 3.0, 1.0), kMinResidualVariance);
  return independent_share / (variance + shared_sigma * shared_sigma * independent_share * n);
}

/// The prior's Mahalanobis residual at T: δ = T − prior, Λδ and δᵀΛδ.
struct PriorTerms {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();  // Λδ
  double cost = 0.0;                                   // δᵀΛδ
};

PriorTerms PriorAt(const MotionPrior& prior, const Pose2& T) {
  const Eigen::Vector3d delta(T.x - prior.pose.x, T.y - prior.pose.y, WrapAngle(T.theta - prior.pose.theta));
  PriorTerms p;
  p.weighted = prior.information * delta;
  p.cost = delta.dot(p.weighted);
  return p;
}

Pose2 Step(const Pose2& T, const Eigen::Vector3d& d) { return Pose2(T.x + d.x(), T.y + d.y(), WrapAngle(T.theta + d.z())); }

/// Largest displacement of a point of RMS radius `radius` under step d.
double Motion(const Eigen::Vector3d& d, double radius) { return std::hypot(d.x(), d.y()) + std::abs(d.z()) * radius; }

struct LevelResult {
  Pose2 T;
  int iterations = 0;
  bool converged = false;
};

/// What every level shares: the points, the prior, and how the points are weighted.
struct Problem {
  const std::vector<Eigen::Vector2d>& pts;
  const MotionPrior& prior;
  bool has_prior = false;
  double n = 0.0;
  double independent_share = 1.0;  // n_eff / n
  double radius = 1.0;             // RMS radius of the points [m]
  double shared_sigma = 0.0;       // MatchConfig::shared_sigma_m in residual units of the finest level
  double Weight(double point_cost) const {
    return has_prior ? PointWeight(point_cost, n, independent_share, shared_sigma) : 1.0;
  }
};

LevelResult GradientAscent(const LikelihoodField& field, const Problem& pb, Pose2 T, const MatchConfig& config,
                           double step_m) {
  LevelResult r;
  PointTerms lin = Linearize(field, pb.pts, T);
  PriorTerms pri = PriorAt(pb.prior, T);
  double w = pb.Weight(lin.cost);
  double eta = step_m;
  for (; r.iterations < config.max_iterations; ++r.iterations) {
    // Eq. 1 with θ scaled by the radius: a step of length η in (x, y, ρθ).
    Eigen::Vector3d g = w * lin.gradient - pri.weighted;
    g.z() /= pb.radius;
    const double norm = g.norm();
    if (norm <= 0.0) {
      r.converged = true;
      break;
    }
    Eigen::Vector3d d = eta * g / norm;
    d.z() /= pb.radius;
    const Pose2 candidate = Step(T, d);
    const PointTerms next = Linearize(field, pb.pts, candidate);
    const PriorTerms next_pri = PriorAt(pb.prior, candidate);
    if (w * next.score - 0.5 * next_pri.cost > w * lin.score - 0.5 * pri.cost) {
      T = candidate;
      lin = next;
      pri = next_pri;
      w = pb.Weight(lin.cost);
      eta *= 1.2;
    } else {
      eta *= 0.5;
    }
    if (eta < config.min_step_m) {
      r.converged = true;
      break;
    }
  }
  r.T = T;
  return r;
}

LevelResult LevenbergMarquardt(const LikelihoodField& field, const Problem& pb, Pose2 T, const MatchConfig& config,
                               double min_step_m) {
  LevelResult r;
  PointTerms lin = Linearize(field, pb.pts, T);
  PriorTerms pri = PriorAt(pb.prior, T);
  double w = pb.Weight(lin.cost);
  double lambda = config.lambda;
  for (; r.iterations < config.max_iterations; ++r.iterations) {
    const Eigen::Matrix3d H = w * lin.H + pb.prior.information;
    Eigen::Matrix3d A = H;
    A.diagonal() += lambda * H.diagonal() + Eigen::Vector3d::Constant(1e-9 * w * pb.n);
    // Minimise w Σ (1 − F)² + δᵀΛδ: J_r = −∂F, so the damped Gauss–Newton step solves
    // A d = w Σ ∂F (1 − F) − Λδ.
    const Eigen::Vector3d d = A.ldlt().solve(w * lin.b - pri.weighted);
    if (!d.allFinite()) break;
    const Pose2 candidate = Step(T, d);
    const PointTerms next = Linearize(field, pb.pts, candidate);
    const PriorTerms next_pri = PriorAt(pb.prior, candidate);
    if (w * next.cost + next_pri.cost < w * lin.cost + pri.cost) {
      T = candidate;
      lin = next;
      pri = next_pri;
      w = pb.Weight(lin.cost);
      lambda = std::max(lambda / 10.0, 1e-7);
      if (Motion(d, pb.radius) < min_step_m) {
        r.converged = true;
        break;
      }
    } else {
      lambda = lambda == 0.0 ? 1e-3 : lambda * 10.0;
      if (lambda > 1e6) {
        r.converged = true;
        break;
      }
    }
  }
  r.T = T;
  return r;
}

/// Share of the points that start a new finest cell along the scan (consecutive beams in one
/// cell count once): n_eff / n.
double IndependentShare(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, const Pose2& T) {
  std::size_t runs = 0;
  long long last = -1;
  const Eigen::Vector2d o = field.origin_world();
  for (const auto& p : pts) {
    const Eigen::Vector2d q = T * p;
    const long long cx = (long long)std::floor((q.x() - o.x()) / field.resolution_m());
    const long long cy = (long long)std::floor((q.y() - o.y()) / field.resolution_m());
    const long long cell = cy * (long long)(field.width() + 2) + cx;
    if (cell != last) ++runs;
    last = cell;
  }
  return pts.empty() ? 1.0 : double(runs) / double(pts.size());
}

/// The coarsest level the match needs: all of them without a (full-rank) prior; with one, the
/// finest level whose fall-off covers prior_levels_sigma × the prior's largest point
/// displacement σ (translation σ along its worst axis + RMS radius × θ σ).
int CoarsestLevel(const FieldPyramid& pyramid, const MotionPrior& prior, double radius, const MatchConfig& config) {
  const int coarsest = int(pyramid.levels.size()) - 1;
  if (config.prior_levels_sigma <= 0.0) return coarsest;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(prior.information);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return coarsest;
  const Eigen::Matrix3d covariance = ldlt.solve(Eigen::Matrix3d::Identity());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> xy(covariance.topLeftCorner<2, 2>());
  const double sigma = std::sqrt(std::max(xy.eigenvalues().maxCoeff(), 0.0)) +
                       radius * std::sqrt(std::max(covariance(2, 2), 0.0));
  for (int k = 0; k < coarsest; ++k)
    if (pyramid.levels[std::size_t(k)].max_distance_m() >= config.prior_levels_sigma * sigma) return k;
  return coarsest;
}

}  // namespace

MatchResult MatchScan(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& points_robot,
                      const Pose2& initial, const MatchConfig& config) {
  Validate(config);
  MotionPrior prior;
  prior.pose = initial;
  const auto w = [](double sigma) { return sigma > 0.0 ? 1.0 / (sigma * sigma) : 0.0; };
  prior.information.diagonal() << w(config.prior_sigma_m), w(config.prior_sigma_m), w(config.prior_sigma_rad);
  return MatchScan(pyramid, points_robot, prior, config);
}

MatchResult MatchScan(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& points_robot,
                      const MotionPrior& prior, const MatchConfig& config) {
  Validate(config);
  MatchResult result;
  result.T_world_robot = prior.pose;
  if (points_robot.empty()) return result;
  if (pyramid.levels.empty() || pyramid.levels.front().status() != FieldStatus::kOk) {
    result.status = MatchStatus::kNoField;
    return result;
  }
  if (!prior.information.allFinite())
    throw std::invalid_argument("MatchScan: the prior's information matrix is not finite");
  const LikelihoodField& finest = pyramid.levels.front();
  Problem pb{points_robot, prior};
  pb.has_prior = prior.information.cwiseAbs().maxCoeff() > 0.0;
  pb.n = double(points_robot.size());
  pb.independent_share = IndependentShare(finest, points_robot, prior.pose);
  pb.shared_sigma = config.shared_sigma_m / finest.max_distance_m();  // r = 1 − F = distance / fall-off
  double r2 = 0.0;
  for (const auto& p : points_robot) r2 += p.squaredNorm();
  pb.radius = std::max(std::sqrt(r2 / pb.n), 0.1);
  Pose2 T = prior.pose;
  bool converged = true;
  for (int k = CoarsestLevel(pyramid, prior, pb.radius, config); k >= 0; --k) {
    const LikelihoodField& field = pyramid.levels[std::size_t(k)];
    if (field.status() != FieldStatus::kOk) continue;
    // Coarser levels only have to land within reach of the next finer one: their stop
    // threshold grows with their cell (2^k × min_step_m).
    const double scale = std::ldexp(1.0, k);
    const LevelResult level = config.method == MatchMethod::kGradientAscent
                                  ? GradientAscent(field, pb, T, config, config.step_m * scale)
                                  : LevenbergMarquardt(field, pb, T, config, config.min_step_m * scale);
    T = level.T;
    result.iterations += level.iterations;
    if (k == 0) converged = level.converged;
  }
  result.T_world_robot = T;
  const PointTerms at = Linearize(finest, points_robot, T);
  result.score = at.score / pb.n;
  result.information = PointWeight(at.cost, pb.n, pb.independent_share, pb.shared_sigma) * at.H;
  result.status = converged ? MatchStatus::kConverged : MatchStatus::kMaxIterations;
  return result;
}

}  // namespace facet::scanmatch
