#include "facet/polygon/plane_frame.hpp"

#include <cmath>

namespace facet::polygon {

PlaneFrame PlaneFrame::Of(const Plane& plane) {
  const Eigen::Vector3d& n = plane.normal;
  // Seed 000 §III-A: the sines and cosines of α (about z) and β (about y), not the angles.
  const double s_xy = std::hypot(n.x(), n.y());
  const double cos_a = s_xy > 1e-15 ? n.x() / s_xy : 1.0;
  const double sin_a = s_xy > 1e-15 ? n.y() / s_xy : 0.0;
  const double cos_b = n.z();
  const double sin_b = s_xy;
  Eigen::Matrix3d rz;  // Rz(−α)
  rz << cos_a, sin_a, 0.0, -sin_a, cos_a, 0.0, 0.0, 0.0, 1.0;
  Eigen::Matrix3d ry;  // Ry(−β)
  ry << cos_b, 0.0, -sin_b, 0.0, 1.0, 0.0, sin_b, 0.0, cos_b;
  const Eigen::Matrix3d r = ry * rz;  // maps n to (0, 0, 1)
  PlaneFrame frame;
  frame.axis_u = r.row(0).transpose();
  frame.axis_v = r.row(1).transpose();
  frame.normal = r.row(2).transpose();
  frame.origin = -plane.d * n;  // the translation t = d·n moves this point to 0
  return frame;
}

}  // namespace facet::polygon
