#include "facet/scanmatch/scan_match.hpp"

#include <Eigen/Cholesky>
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
}

double MeanScore(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points_robot,
                 const Pose2& T_world_robot) {
  if (points_robot.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& p : points_robot) sum += field.Value(T_world_robot * p);
  return sum / double(points_robot.size());
}

namespace {

/// Score, its gradient and the Gauss–Newton system of the residuals 1 − F at pose T.
struct Linearization {
  double score = 0.0;                              // Σ F
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  // ∂ΣF/∂(x, y, θ)
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();         // Σ JᵀJ, J = ∂r/∂(x, y, θ) = −∂F/∂(x, y, θ)
  Eigen::Vector3d b = Eigen::Vector3d::Zero();         // −Σ Jᵀ r = Σ ∂F (1 − F)
  double cost = 0.0;                                   // Σ r² = Σ (1 − F)²
};

/// Residuals (T − prior)/σ of the motion prior; weights 1/σ² (0 when σ = 0).
struct Prior {
  Pose2 pose;
  Eigen::Vector3d weight = Eigen::Vector3d::Zero();
};

Linearization Linearize(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, const Pose2& T,
                        const Prior& prior) {
  Linearization lin;
  const Eigen::Vector3d delta(T.x - prior.pose.x, T.y - prior.pose.y, WrapAngle(T.theta - prior.pose.theta));
  const Eigen::Vector3d wd = prior.weight.cwiseProduct(delta);
  lin.cost += delta.dot(wd);
  lin.score -= 0.5 * delta.dot(wd);
  lin.gradient -= wd;
  lin.b -= wd;
  lin.H.diagonal() += prior.weight;
  const double c = std::cos(T.theta), s = std::sin(T.theta);
  for (const auto& p : pts) {
    const Eigen::Vector2d q = T * p;
    Eigen::Vector2d g;
    const double f = field.Value(q, &g);
    lin.score += f;
    lin.cost += (1.0 - f) * (1.0 - f);
    const Eigen::Vector2d dq_dtheta(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
    const Eigen::Vector3d j(g.x(), g.y(), g.dot(dq_dtheta));  // ∂F/∂(x, y, θ)
    lin.gradient += j;
    lin.H += j * j.transpose();
    lin.b += j * (1.0 - f);
  }
  return lin;
}

Pose2 Step(const Pose2& T, const Eigen::Vector3d& d) { return Pose2(T.x + d.x(), T.y + d.y(), WrapAngle(T.theta + d.z())); }

/// Largest displacement of a point of RMS radius `radius` under step d.
double Motion(const Eigen::Vector3d& d, double radius) { return std::hypot(d.x(), d.y()) + std::abs(d.z()) * radius; }

struct LevelResult {
  Pose2 T;
  int iterations = 0;
  bool converged = false;
};

LevelResult GradientAscent(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, Pose2 T,
                           const Prior& prior, const MatchConfig& config, double radius, double step_m) {
  LevelResult r;
  Linearization lin = Linearize(field, pts, T, prior);
  double eta = step_m;
  for (; r.iterations < config.max_iterations; ++r.iterations) {
    // Eq. 1 with θ scaled by the radius: a step of length η in (x, y, ρθ).
    Eigen::Vector3d g = lin.gradient;
    g.z() /= radius;
    const double norm = g.norm();
    if (norm <= 0.0) {
      r.converged = true;
      break;
    }
    Eigen::Vector3d d = eta * g / norm;
    d.z() /= radius;
    const Pose2 candidate = Step(T, d);
    const Linearization next = Linearize(field, pts, candidate, prior);
    if (next.score > lin.score) {
      T = candidate;
      lin = next;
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

LevelResult LevenbergMarquardt(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, Pose2 T,
                               const Prior& prior, const MatchConfig& config, double radius) {
  LevelResult r;
  Linearization lin = Linearize(field, pts, T, prior);
  double lambda = config.lambda;
  const double n = double(pts.size());
  for (; r.iterations < config.max_iterations; ++r.iterations) {
    Eigen::Matrix3d A = lin.H;
    A.diagonal() += lambda * lin.H.diagonal() + Eigen::Vector3d::Constant(1e-9 * n);
    // Minimise Σ (1 − F)²: J_r = −∂F, so the damped Gauss–Newton step solves A d = Σ ∂F (1 − F).
    const Eigen::Vector3d d = A.ldlt().solve(lin.b);
    if (!d.allFinite()) break;
    const Pose2 candidate = Step(T, d);
    const Linearization next = Linearize(field, pts, candidate, prior);
    if (next.cost < lin.cost) {
      T = candidate;
      lin = next;
      lambda = std::max(lambda / 10.0, 1e-7);
      if (Motion(d, radius) < config.min_step_m) {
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

}  // namespace

MatchResult MatchScan(const FieldPyramid& pyramid, const std::vector<Eigen::Vector2d>& points_robot,
                      const Pose2& initial, const MatchConfig& config) {
  Validate(config);
  MatchResult result;
  result.T_world_robot = initial;
  if (points_robot.empty()) return result;
  if (pyramid.levels.empty() || pyramid.levels.front().status() != FieldStatus::kOk) {
    result.status = MatchStatus::kNoField;
    return result;
  }
  double r2 = 0.0;
  for (const auto& p : points_robot) r2 += p.squaredNorm();
  const double radius = std::max(std::sqrt(r2 / double(points_robot.size())), 0.1);
  Pose2 T = initial;
  Prior prior;
  prior.pose = initial;
  const auto w = [](double sigma) { return sigma > 0.0 ? 1.0 / (sigma * sigma) : 0.0; };
  prior.weight = {w(config.prior_sigma_m), w(config.prior_sigma_m), w(config.prior_sigma_rad)};
  bool converged = true;
  for (int k = int(pyramid.levels.size()) - 1; k >= 0; --k) {
    const LikelihoodField& field = pyramid.levels[std::size_t(k)];
    if (field.status() != FieldStatus::kOk) continue;
    const LevelResult level = config.method == MatchMethod::kGradientAscent
                                  ? GradientAscent(field, points_robot, T, prior, config, radius,
                                                   config.step_m * std::ldexp(1.0, k))
                                  : LevenbergMarquardt(field, points_robot, T, prior, config, radius);
    T = level.T;
    result.iterations += level.iterations;
    if (k == 0) converged = level.converged;
  }
  result.T_world_robot = T;
  result.score = MeanScore(pyramid.levels.front(), points_robot, T);
  result.status = converged ? MatchStatus::kConverged : MatchStatus::kMaxIterations;
  return result;
}

}  // namespace facet::scanmatch
