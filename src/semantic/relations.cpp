#include "facet/semantic/relations.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "facet/core/validate.hpp"
#include "facet/core/angles.hpp"

namespace facet::semantic {

namespace {


// Trimmed range of the values (extent without the trim fraction of points at either end).
double TrimmedRange(std::vector<double>& v, double trim) {
  const auto n = v.size();
  const auto k = static_cast<std::size_t>(std::floor(trim * static_cast<double>(n - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  const double lo = v[k];
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n - 1 - k), v.end());
  return v[n - 1 - k] - lo;
}

}  // namespace

void Validate(const RelationConfig& c) {
  RequireConfig("RelationConfig", std::abs(c.up.norm() - 1.0) < 1e-6, "up (norm)", c.up.norm(), "1");
  RequireConfig("RelationConfig", c.angle_tol_deg > 0 && c.angle_tol_deg < 45, "angle_tol_deg",
                c.angle_tol_deg, "in (0, 45)");
  RequireConfig("RelationConfig", c.orientation_tol_deg > 0 && c.orientation_tol_deg < 45,
                "orientation_tol_deg", c.orientation_tol_deg, "in (0, 45)");
  RequireConfig("RelationConfig", c.height_tol_m >= 0 && std::isfinite(c.height_tol_m), "height_tol_m",
                c.height_tol_m, ">= 0");
  RequireConfig("RelationConfig", c.small_up_m >= 0, "small_up_m", c.small_up_m, ">= 0");
  RequireConfig("RelationConfig", c.small_side_m >= 0, "small_side_m", c.small_side_m, ">= 0");
  RequireConfig("RelationConfig", c.door_min_up_m <= c.door_max_up_m, "door_min_up_m", c.door_min_up_m,
                "<= door_max_up_m");
  RequireConfig("RelationConfig", c.door_min_side_m <= c.door_max_side_m, "door_min_side_m",
                c.door_min_side_m, "<= door_max_side_m");
  RequireConfig("RelationConfig", c.extent_trim >= 0 && c.extent_trim < 0.5, "extent_trim", c.extent_trim,
                "in [0, 0.5)");
}

Relation Orientation(const Plane& p, const RelationConfig& c) {
  const double cos_up = std::abs(p.normal.dot(c.up));
  if (cos_up >= std::cos(c.orientation_tol_deg * kDegToRad)) return Relation::kHorizontal;
  if (cos_up <= std::sin(c.orientation_tol_deg * kDegToRad)) return Relation::kVertical;
  return Relation::kSlanted;
}

std::optional<Relation> Size(const PlaneObservation& p, const RelationConfig& c) {
  if (!p.extent) return std::nullopt;
  const PlaneExtent& e = *p.extent;
  if (Orientation(p.plane, c) == Relation::kVertical) {
    if (e.up_m < c.small_up_m) return Relation::kSmall;
    if (e.up_m >= c.door_min_up_m && e.up_m <= c.door_max_up_m && e.side_m >= c.door_min_side_m &&
        e.side_m <= c.door_max_side_m)
      return Relation::kDoorSize;
    return Relation::kLarge;
  }
  return std::max(e.up_m, e.side_m) < c.small_side_m ? Relation::kSmall : Relation::kLarge;
}

Relation Angle(const Plane& a, const Plane& b, const RelationConfig& c) {
  const double angle = std::acos(std::clamp(std::abs(a.normal.dot(b.normal)), 0.0, 1.0)) / kDegToRad;  // [0, 90]
  if (angle <= c.angle_tol_deg) return Relation::kParallel;
  if (angle >= 90.0 - c.angle_tol_deg) return Relation::kOrthogonal;
  return Relation::kOblique;
}

Relation Height(const PlaneObservation& a, const PlaneObservation& b, const RelationConfig& c) {
  const double dh = c.up.dot(a.centroid - b.centroid);
  if (dh > c.height_tol_m) return Relation::kAbove;
  if (dh < -c.height_tol_m) return Relation::kUnder;
  return Relation::kEqualHeight;
}

std::optional<PlaneExtent> MeasureExtent(const Plane& plane, const std::vector<Eigen::Vector3d>& points,
                                         const RelationConfig& c) {
  if (points.size() < 3) return std::nullopt;
  const Eigen::Vector3d& n = plane.normal;
  Eigen::Vector3d in_up = c.up - c.up.dot(n) * n;  // the in-plane direction closest to up
  const bool horizontal = in_up.norm() < std::sin(c.orientation_tol_deg * kDegToRad);
  std::vector<double> u, s;
  u.reserve(points.size());
  s.reserve(points.size());
  if (horizontal) {  // principal axes of the points in the plane
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
    const Eigen::Vector3d any = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = n.cross(any).normalized(), e2 = n.cross(e1);
    const double a = e1.dot(cov * e1), b = e2.dot(cov * e2), h = e1.dot(cov * e2);
    const double theta = 0.5 * std::atan2(2 * h, a - b);
    in_up = std::cos(theta) * e1 + std::sin(theta) * e2;
  } else {
    in_up.normalize();
  }
  const Eigen::Vector3d side = n.cross(in_up);
  for (const auto& p : points) {
    u.push_back(in_up.dot(p));
    s.push_back(side.dot(p));
  }
  PlaneExtent e;
  e.up_m = TrimmedRange(u, c.extent_trim);
  e.side_m = TrimmedRange(s, c.extent_trim);
  if (horizontal) {  // no up direction: the larger extent is side_m, the smaller up_m
    if (e.up_m > e.side_m) std::swap(e.up_m, e.side_m);
  }
  return e;
}

CompiledRelations CompileRelations(const std::vector<PlaneObservation>& planes, const RelationConfig& config) {
  Validate(config);
  CompiledRelations r;
  const std::size_t n = planes.size();
  r.plane_count = n;
  r.unary.resize(n);
  r.binary.resize(n * n);
  for (std::size_t i = 0; i < n; ++i) r.unary[i] = {Orientation(planes[i].plane, config), Size(planes[i], config)};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j) r.binary[i * n + j] = {Angle(planes[i].plane, planes[j].plane, config), Height(planes[i], planes[j], config)};
  return r;
}

}  // namespace facet::semantic
