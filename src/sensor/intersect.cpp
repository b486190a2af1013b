#include "intersect.hpp"

#include <algorithm>
#include <cmath>

namespace facet::sensor::detail {
namespace {

void Accept(double t, const Eigen::Vector3d& normal, const Labels& labels, double& t_best, Hit& hit) {
  t_best = t;
  hit.hit = true;
  hit.normal = normal;
  hit.labels = labels;
}

// True when p lies within `tolerance` of an edge of the ring.
bool NearRing(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p, double tolerance) {
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Eigen::Vector2d e = ring[i] - ring[j];
    const double len2 = e.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - ring[j]).dot(e) / len2, 0.0, 1.0) : 0.0;
    if ((ring[j] + s * e - p).squaredNorm() <= tolerance * tolerance) return true;
  }
  return false;
}

// Points this close to an outer edge count as inside, so that polygons sharing an edge (tiled
// ground, wall corners) leave no crack for a ray to slip through.
constexpr double kEdgeTolerance_m = 1e-9;

}  // namespace

bool InsideRing(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

bool IntersectPolygon(const Polygon& polygon, const Eigen::Vector3d& normal,
                      const Eigen::AlignedBox2d& bounds_uv, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d, double t_min, double& t_best, Hit& hit) {
  const double denom = normal.dot(d);
  if (std::abs(denom) < 1e-12) return false;
  const double t = normal.dot(polygon.origin - o) / denom;
  if (!(t > t_min && t < t_best)) return false;
  const Eigen::Vector3d q = o + t * d - polygon.origin;
  const Eigen::Vector2d uv(q.dot(polygon.axis_u), q.dot(polygon.axis_v));
  if (!bounds_uv.contains(uv)) return false;
  bool inside = InsideRing(polygon.outer, uv) || NearRing(polygon.outer, uv, kEdgeTolerance_m);
  for (const auto& hole : polygon.holes)
    if (InsideRing(hole, uv)) inside = !inside;
  if (!inside) return false;
  Accept(t, normal, polygon.labels, t_best, hit);
  return true;
}

bool IntersectBox(const Box& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                  double& t_best, Hit& hit) {
  const Eigen::Matrix3d R = box.T_world_box.rotation.toRotationMatrix();
  const Eigen::Vector3d ol = R.transpose() * (o - box.T_world_box.translation);
  const Eigen::Vector3d dl = R.transpose() * d;
  const Eigen::Vector3d& h = box.half_extents;
  double t_enter = -1e300, t_exit = 1e300;
  int face_enter = -1, face_exit = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dl[k]) < 1e-15) {
      if (ol[k] < -h[k] || ol[k] > h[k]) return false;
      continue;
    }
    double t0 = (-h[k] - ol[k]) / dl[k];  // crossing the −k face
    double t1 = (h[k] - ol[k]) / dl[k];   // crossing the +k face
    int f0 = 2 * k, f1 = 2 * k + 1;
    if (t0 > t1) {
      std::swap(t0, t1);
      std::swap(f0, f1);
    }
    if (t0 > t_enter) {
      t_enter = t0;
      face_enter = f0;
    }
    if (t1 < t_exit) {
      t_exit = t1;
      face_exit = f1;
    }
  }
  if (t_enter > t_exit) return false;
  double t = t_enter;
  int face = face_enter;
  if (!(t > t_min)) {  // origin inside the box: the exit face is seen from within
    t = t_exit;
    face = face_exit;
  }
  if (face < 0 || !(t > t_min && t < t_best)) return false;
  Eigen::Vector3d nl = Eigen::Vector3d::Zero();
  nl[face / 2] = (face % 2 == 0) ? -1.0 : 1.0;
  Labels labels = box.labels;
  labels.plane_id = box.labels.plane_id == 0 ? 0 : box.labels.plane_id + static_cast<std::uint32_t>(face);
  Accept(t, R * nl, labels, t_best, hit);
  return true;
}

bool IntersectCylinder(const Cylinder& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                       double& t_best, Hit& hit) {
  const Eigen::Vector3d axis_full = c.top - c.base;
  const double length = axis_full.norm();
  const Eigen::Vector3d a = axis_full / length;
  const Eigen::Vector3d w = o - c.base;
  const Eigen::Vector3d dp = d - d.dot(a) * a;
  const Eigen::Vector3d wp = w - w.dot(a) * a;
  bool found = false;
  const double qa = dp.squaredNorm();
  if (qa > 1e-18) {
    const double qb = dp.dot(wp);
    const double qc = wp.squaredNorm() - c.radius_m * c.radius_m;
    const double disc = qb * qb - qa * qc;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (const double t : {(-qb - s) / qa, (-qb + s) / qa}) {
        if (!(t > t_min && t < t_best)) continue;
        const double along = (w + t * d).dot(a);
        if (along < 0.0 || along > length) continue;
        const Eigen::Vector3d radial = wp + t * dp;
        Accept(t, radial / c.radius_m, c.labels, t_best, hit);
        found = true;
        break;
      }
    }
  }
  if (c.capped) {
    const double da = d.dot(a);
    if (std::abs(da) > 1e-15) {
      for (const double h : {0.0, length}) {
        const double t = (h - w.dot(a)) / da;
        if (!(t > t_min && t < t_best)) continue;
        const Eigen::Vector3d radial = wp + t * dp;
        if (radial.squaredNorm() > c.radius_m * c.radius_m) continue;
        Accept(t, h == 0.0 ? Eigen::Vector3d(-a) : a, c.labels, t_best, hit);
        found = true;
      }
    }
  }
  return found;
}

bool IntersectSphere(const Sphere& sphere, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                     double& t_best, Hit& hit) {
  const Eigen::Vector3d w = o - sphere.center;
  const double b = w.dot(d);
  const double c = w.squaredNorm() - sphere.radius_m * sphere.radius_m;
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  for (const double t : {-b - s, -b + s}) {
    if (!(t > t_min && t < t_best)) continue;
    Accept(t, (w + t * d) / sphere.radius_m, sphere.labels, t_best, hit);
    return true;
  }
  return false;
}

}  // namespace facet::sensor::detail
