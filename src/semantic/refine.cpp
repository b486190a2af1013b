#include "facet/semantic/refine.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "refine_energy.hpp"
#include "facet/core/angles.hpp"

namespace facet::semantic {

namespace {


// The plane through the moments' centroid along the least scatter direction, normal on `hint`'s side.
void Refit(ModelPlane& p, const Eigen::Vector3d& hint) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.scatter);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(hint) < 0) n = -n;
  p.plane.normal = n;
  p.plane.d = -n.dot(p.centroid);
}

ModelPlane Combine(const ModelPlane& a, const ModelPlane& b) {
  ModelPlane m;
  m.label = a.label;
  m.points = a.points + b.points;
  const double na = static_cast<double>(a.points), nb = static_cast<double>(b.points);
  m.centroid = (na * a.centroid + nb * b.centroid) / (na + nb);
  const Eigen::Vector3d da = a.centroid - m.centroid, db = b.centroid - m.centroid;
  m.scatter = a.scatter + b.scatter + na * da * da.transpose() + nb * db * db.transpose();
  m.box_min = a.box_min.cwiseMin(b.box_min);
  m.box_max = a.box_max.cwiseMax(b.box_max);
  m.members = a.members;
  m.members.insert(m.members.end(), b.members.begin(), b.members.end());
  Refit(m, a.plane.normal);
  return m;
}

bool Neighbours(const ModelPlane& a, const ModelPlane& b, const MergeConfig& c) {
  if (a.label != b.label) return false;
  if (std::abs(a.plane.normal.dot(b.plane.normal)) < std::cos(c.angle_deg * kDegToRad)) return false;
  if (std::abs(a.plane.SignedDistance(b.centroid)) > c.distance_m) return false;
  if (std::abs(b.plane.SignedDistance(a.centroid)) > c.distance_m) return false;
  const Eigen::Vector3d gap =
      (a.box_min - b.box_max).cwiseMax(b.box_min - a.box_max).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm() <= c.gap_m;
}

double ConstraintViolationMax(const std::vector<ModelPlane>& planes, const std::vector<PlaneConstraint>& cs) {
  double worst = 0.0;
  for (const PlaneConstraint& c : cs) worst = std::max(worst, ViolationDeg(planes[c.i].plane, planes[c.j].plane, c.kind));
  return worst;
}

}  // namespace

std::string ToString(Optimizer o) {
  switch (o) {
    case Optimizer::kPowell: return "powell";
    case Optimizer::kSimplex: return "simplex";
    case Optimizer::kLevenbergMarquardt: return "lm";
  }
  return "?";
}

std::string ToString(RefineStatus s) {
  switch (s) {
    case RefineStatus::kOk: return "ok";
    case RefineStatus::kNothingToRefine: return "nothing_to_refine";
    case RefineStatus::kNoConstraints: return "no_constraints";
    case RefineStatus::kFailed: return "failed";
  }
  return "?";
}

void Validate(const RefineConfig& c) {
  const auto require = [](bool ok, const char* field, double v, const char* rule) {
    if (!ok)
      throw std::invalid_argument(std::string("RefineConfig.") + field + " = " + std::to_string(v) + ": must be " + rule);
  };
  require(c.merge.angle_deg >= 0 && c.merge.angle_deg < 90, "merge.angle_deg", c.merge.angle_deg, "in [0, 90)");
  require(c.merge.distance_m >= 0, "merge.distance_m", c.merge.distance_m, ">= 0");
  require(c.merge.gap_m >= 0, "merge.gap_m", c.merge.gap_m, ">= 0");
  require(c.constraint_weight >= 0 && std::isfinite(c.constraint_weight), "constraint_weight", c.constraint_weight,
          ">= 0 and finite");
  require(c.max_evaluations >= 1, "max_evaluations", static_cast<double>(c.max_evaluations), ">= 1");
  require(c.relative_tolerance > 0, "relative_tolerance", c.relative_tolerance, "> 0");
  Validate(c.relations);
}

ModelPlane DescribeModelPlane(const std::vector<Eigen::Vector3d>& points, std::size_t label,
                              const Plane& orientation_hint) {
  ModelPlane p;
  p.label = label;
  p.points = points.size();
  if (points.empty()) return p;
  p.box_min = p.box_max = points.front();
  for (const auto& x : points) {
    p.centroid += x;
    p.box_min = p.box_min.cwiseMin(x);
    p.box_max = p.box_max.cwiseMax(x);
  }
  p.centroid /= static_cast<double>(points.size());
  for (const auto& x : points) p.scatter += (x - p.centroid) * (x - p.centroid).transpose();
  Refit(p, orientation_hint.normal);
  return p;
}

std::vector<ModelPlane> MergeSameLabel(const std::vector<ModelPlane>& planes, const MergeConfig& config,
                                       std::size_t wildcard_id) {
  std::vector<std::size_t> order(planes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return planes[a].points > planes[b].points; });
  std::vector<bool> used(planes.size(), false);
  std::vector<ModelPlane> out;
  for (const std::size_t i : order) {
    if (used[i]) continue;
    used[i] = true;
    ModelPlane m = planes[i];
    if (m.members.empty()) m.members = {i};
    for (bool grew = m.label != wildcard_id; grew;) {
      grew = false;
      for (const std::size_t j : order) {
        if (used[j] || !Neighbours(m, planes[j], config)) continue;
        ModelPlane other = planes[j];
        if (other.members.empty()) other.members = {j};
        m = Combine(m, other);
        used[j] = true;
        grew = true;
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<PlaneConstraint> FindConstraints(const std::vector<ModelPlane>& planes, const RefineConfig& config) {
  std::vector<PlaneConstraint> out;
  for (std::size_t i = 0; i < planes.size(); ++i)
    for (std::size_t j = i + 1; j < planes.size(); ++j) {
      if (planes[i].label == config.wildcard_id || planes[j].label == config.wildcard_id) continue;
      const Relation a = Angle(planes[i].plane, planes[j].plane, config.relations);
      if (a == Relation::kParallel || a == Relation::kOrthogonal) out.push_back({i, j, a});
    }
  return out;
}

double ViolationDeg(const Plane& a, const Plane& b, Relation kind) {
  const double angle = std::acos(std::clamp(std::abs(a.normal.dot(b.normal)), 0.0, 1.0)) / kDegToRad;  // [0, 90]
  return kind == Relation::kParallel ? angle : 90.0 - angle;
}

RefineResult RefineModel(const std::vector<ModelPlane>& planes, const RefineConfig& config) {
  Validate(config);
  RefineResult r;
  r.planes = MergeSameLabel(planes, config.merge, config.wildcard_id);
  r.merged_away = planes.size() - r.planes.size();
  r.constraints = FindConstraints(r.planes, config);
  const detail::EnergyModel model(r.planes, r.constraints, config.constraint_weight, config.wildcard_id);
  if (model.VariablePlanes() == 0) {
    r.status = RefineStatus::kNothingToRefine;
    return r;
  }
  std::vector<double> x(model.ParameterCount(), 0.0);
  r.energy_before = model.Energy(x.data());
  r.point_term_before = model.PointTerm(x.data());
  r.max_violation_before_deg = ConstraintViolationMax(r.planes, r.constraints);
  bool failed = false;
  r.evaluations = config.optimizer == Optimizer::kLevenbergMarquardt
                      ? detail::MinimiseCeres(model, config, x, failed)
                      : detail::MinimiseNlopt(model, config.optimizer, config, x, failed);
  r.planes = model.Apply(r.planes, x.data());
  r.energy_after = model.Energy(x.data());
  r.point_term_after = model.PointTerm(x.data());
  double n = 0.0;
  for (const ModelPlane& p : r.planes)
    if (p.label != config.wildcard_id) n += static_cast<double>(p.points);
  r.rms_before_m = n > 0 ? std::sqrt(r.point_term_before / n) : 0.0;
  r.rms_after_m = n > 0 ? std::sqrt(r.point_term_after / n) : 0.0;
  r.max_violation_after_deg = ConstraintViolationMax(r.planes, r.constraints);
  r.status = failed ? RefineStatus::kFailed : r.constraints.empty() ? RefineStatus::kNoConstraints : RefineStatus::kOk;
  return r;
}

Eigen::Matrix3d AxisAlignment(const std::vector<ModelPlane>& planes, const Eigen::Vector3d& up,
                              double orientation_tol_deg, std::size_t wildcard_id) {
  RelationConfig rc;
  rc.up = up;
  rc.orientation_tol_deg = orientation_tol_deg;
  const ModelPlane* horizontal = nullptr;
  const ModelPlane* vertical = nullptr;
  for (const ModelPlane& p : planes) {
    if (p.label == wildcard_id) continue;
    const Relation o = Orientation(p.plane, rc);
    if (o == Relation::kHorizontal && (!horizontal || p.points > horizontal->points)) horizontal = &p;
    if (o == Relation::kVertical && (!vertical || p.points > vertical->points)) vertical = &p;
  }
  if (!horizontal || !vertical) return Eigen::Matrix3d::Identity();
  Eigen::Vector3d h = horizontal->plane.normal;
  if (h.dot(up) < 0) h = -h;
  const Eigen::Vector3d v = (vertical->plane.normal - vertical->plane.normal.dot(h) * h).normalized();
  // Target: the world axis most orthogonal to up, turned about up by the multiple of 90° nearest v.
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(up(k)) < std::abs(up(axis))) axis = k;
  Eigen::Vector3d t = Eigen::Vector3d::Unit(axis);
  t = (t - t.dot(up) * up).normalized();
  Eigen::Vector3d best = t;
  for (const Eigen::Vector3d& c : {t, Eigen::Vector3d(up.cross(t)), Eigen::Vector3d(-t), Eigen::Vector3d(-up.cross(t))})
    if (c.dot(v) > best.dot(v)) best = c;
  Eigen::Matrix3d S, T;
  S << v, h.cross(v), h;
  T << best, up.cross(best), up;
  return T * S.transpose();
}

std::vector<ModelPlane> Rotate(const std::vector<ModelPlane>& planes, const Eigen::Matrix3d& R) {
  std::vector<ModelPlane> out = planes;
  for (ModelPlane& p : out) {
    p.plane.normal = R * p.plane.normal;
    p.centroid = R * p.centroid;
    p.scatter = R * p.scatter * R.transpose();
    const Eigen::Vector3d lo = p.box_min, hi = p.box_max;
    p.box_min = p.box_max = R * lo;
    for (int k = 1; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
      p.box_min = p.box_min.cwiseMin(R * corner);
      p.box_max = p.box_max.cwiseMax(R * corner);
    }
  }
  return out;
}

}  // namespace facet::semantic
