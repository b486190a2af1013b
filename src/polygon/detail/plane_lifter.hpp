#pragma once
// Pixel corners lifted onto a plane along the viewing rays: the camera model (or the pixels'
// points) and, with a distortion-free model, one homography per plane (outline_organized.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include "label_contours.hpp"
#include "facet/core/camera_fit.hpp"
#include "facet/core/point_cloud.hpp"
#include "facet/polygon/outline.hpp"
#include "facet/polygon/plane_frame.hpp"

namespace facet::polygon::detail {

// The viewing ray through a pixel corner, from the camera model or the pixels' points.
class RayField {
 public:
  explicit RayField(const PointCloud& cloud)
      : cloud_(cloud), origin_(cloud.sensor_pose.translation), rotation_(cloud.sensor_pose.rotation.toRotationMatrix()) {
    // The cloud's intrinsics, or a pinhole fitted to a grid of about 32×24 of its valid pixels
    // (facet::FitCameraModel), accepted only when it reproduces every sample's pixel within
    // kPinholeFitPx (depth noise moves a back-projected point along its ray: x/z stays exact).
    // Some files carry a sensor orientation their points were never rotated by (PCL grabber PCD
    // files: VIEWPOINT with qx = 1, points in the camera frame); only the rays from the origin
    // matter, so the fit may hold in the cloud's own axes. Else (lens distortion, resampled
    // clouds) no model: the rays come from the points.
    // Images under 8 pixels a side are not fitted (too few samples; their own intrinsics still serve).
    constexpr double kPinholeFitPx = 0.05;
    const bool tiny = cloud.width < 8 || cloud.height < 8;
    const CameraFit fit = FitCameraModel(cloud, {.radial = false,
                                                 .max_rms_px = std::numeric_limits<double>::infinity(),
                                                 .max_abs_px = kPinholeFitPx,
                                                 .grid_columns = 32,
                                                 .grid_rows = 24,
                                                 .min_samples = tiny ? std::numeric_limits<std::size_t>::max() : 16});
    if (!fit.ok() || !(fit.intrinsics.fx > 0.0) || !(fit.intrinsics.fy > 0.0)) return;
    intrinsics_ = fit.intrinsics;
    rotation_ = fit.T_frame_camera.rotation.toRotationMatrix();
  }
  /// The camera model (given, or fitted to the points); nullopt: rays from the pixels' points.
  const std::optional<CameraIntrinsics>& intrinsics() const { return intrinsics_; }
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  /// The pixel whose centre is nearest to corner position (x, y) [1/kCornerScale px], clamped.
  std::uint32_t PixelNear(std::int32_t x, std::int32_t y) const {
    auto nearest = [](std::int32_t c, std::uint32_t size) {
      const std::int64_t i = (std::int64_t{c} + kCornerScale / 2) / kCornerScale - (c + kCornerScale / 2 < 0 ? 1 : 0);
      return static_cast<std::uint32_t>(std::clamp<std::int64_t>(i, 0, std::int64_t{size} - 1));
    };
    return nearest(y, cloud_.height) * cloud_.width + nearest(x, cloud_.width);
  }

  /// Direction of the ray through corner `c` (not normalised); nullopt when unknown.
  std::optional<Eigen::Vector3d> Direction(const CornerVertex& c) const {
    if (intrinsics_) {
      const Eigen::Vector2d x = c.Image();
      return rotation_ * intrinsics_->RayThroughPixel(x.x(), x.y());
    }
    // Bilinear in the 2×2 pixels around the corner; a missing one extrapolated from F.
    const int fu = static_cast<int>(c.pixel % cloud_.width), fv = static_cast<int>(c.pixel / cloud_.width);
    const int su = c.x > kCornerScale * fu ? 1 : -1, sv = c.y > kCornerScale * fv ? 1 : -1;
    const double tu = std::abs(c.x - kCornerScale * fu) / double(kCornerScale);
    const double tv = std::abs(c.y - kCornerScale * fv) / double(kCornerScale);
    const auto f = PixelDirection(fu, fv);
    if (!f) return std::nullopt;
    const auto a = PixelDirection(fu + su, fv), b = PixelDirection(fu, fv + sv), ab = PixelDirection(fu + su, fv + sv);
    if (a && b && ab) return (1 - tu) * (1 - tv) * *f + tu * (1 - tv) * *a + (1 - tu) * tv * *b + tu * tv * *ab;
    auto gradient = [&](const std::optional<Eigen::Vector3d>& ahead, int du, int dv) -> Eigen::Vector3d {
      if (ahead) return *ahead - *f;
      if (const auto behind = PixelDirection(fu - du, fv - dv)) return *f - *behind;
      return Eigen::Vector3d::Zero();
    };
    return *f + tu * gradient(a, su, 0) + tv * gradient(b, 0, sv);
  }
  const Eigen::Vector3d& origin() const { return origin_; }

 private:
  std::optional<Eigen::Vector3d> PixelDirection(int u, int v) const {
    if (u < 0 || v < 0 || u >= static_cast<int>(cloud_.width) || v >= static_cast<int>(cloud_.height)) return std::nullopt;
    const std::size_t i = cloud_.Index(static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(v));
    if (!cloud_.IsValid(i)) return std::nullopt;
    const Eigen::Vector3d d = cloud_.points[i].cast<double>() - origin_;
    const double len = d.norm();
    if (!(len > 0.0)) return std::nullopt;
    return d / len;
  }

  const PointCloud& cloud_;
  Eigen::Vector3d origin_;
  Eigen::Matrix3d rotation_;
  std::optional<CameraIntrinsics> intrinsics_;
};

// Ray–plane intersection in plane coordinates; nullopt for rays (nearly) parallel to the plane or
// meeting it behind the sensor.
inline std::optional<Eigen::Vector2d> LiftCorner(const RayField& rays, const CornerVertex& c, const Plane& plane,
                                          const PlaneFrame& frame) {
  const auto dir = rays.Direction(c);
  if (!dir) return std::nullopt;
  const double denom = plane.normal.dot(*dir);
  if (std::abs(denom) <= 1e-6 * dir->norm()) return std::nullopt;
  const double t = -plane.SignedDistance(rays.origin()) / denom;
  if (!(t > 0.0) || !std::isfinite(t)) return std::nullopt;
  return frame.ToPlane(rays.origin() + t * *dir);
}

// Lifts pixel corners onto one plane. With a distortion-free camera model the ray through image
// point x = (x, y, 1) is R·K⁻¹·x, so its intersection with the plane, in plane coordinates, is a
// ratio of linear forms of x (a homography) set up once per plane; otherwise LiftCorner.
class PlaneLifter {
 public:
  PlaneLifter(const RayField& rays, const Plane& plane, const PlaneFrame& frame)
      : rays_(rays), plane_(plane), frame_(frame) {
    const auto& k = rays.intrinsics();
    if (!k || k->HasDistortion()) return;
    Eigen::Matrix3d kinv;
    kinv << 1.0 / k->fx, 0.0, -k->cx / k->fx, 0.0, 1.0 / k->fy, -k->cy / k->fy, 0.0, 0.0, 1.0;
    const Eigen::Matrix3d mt = (rays.rotation() * kinv).transpose();
    cx_ = k->cx;
    cy_ = k->cy;
    inv_fx_ = 1.0 / k->fx;
    inv_fy_ = 1.0 / k->fy;
    hn_ = mt * plane.normal;
    hu_ = mt * frame.axis_u;
    hv_ = mt * frame.axis_v;
    const Eigen::Vector3d q0 = rays.origin() - frame.origin;
    au_ = frame.axis_u.dot(q0);
    av_ = frame.axis_v.dot(q0);
    s_ = -plane.SignedDistance(rays.origin());
    homography_ = true;
  }
  std::optional<Eigen::Vector2d> Lift(const CornerVertex& c) const {
    if (!homography_) return LiftCorner(rays_, c, plane_, frame_);
    const Eigen::Vector3d x(c.x / double(kCornerScale), c.y / double(kCornerScale), 1.0);
    const double denom = hn_.dot(x);
    // The same parallel test as LiftCorner: |n·dir| <= 1e-6·|dir|, dir = R·K⁻¹·x.
    const double rx = (x.x() - cx_) * inv_fx_, ry = (x.y() - cy_) * inv_fy_;  // K⁻¹·x = (rx, ry, 1)
    if (denom * denom <= 1e-12 * (rx * rx + ry * ry + 1.0)) return std::nullopt;
    const double t = s_ / denom;
    if (!(t > 0.0) || !std::isfinite(t)) return std::nullopt;
    return Eigen::Vector2d(au_ + t * hu_.dot(x), av_ + t * hv_.dot(x));
  }
  /// Whether Lift succeeds at every image point of the box [x0, x1]×[y0, y1] [px], so that
  /// LiftInFront may be used there. n·x is affine, so with one sign at the four corners its
  /// smallest magnitude over the box is at a corner, and |K⁻¹·x|² is convex, so its largest value
  /// is at a corner: the parallel test then holds everywhere (with a margin of 4 for rounding, and
  /// |n·x| far above the rounding of its terms), t = s / (n·x) keeps the corners' sign and is
  /// bounded by |s| / min |n·x|.
  bool InFrontOnBox(double x0, double y0, double x1, double y1) const {
    if (!homography_) return false;
    double d_min = std::numeric_limits<double>::infinity(), r_max = 0.0, scale = 0.0;
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(x0, y0, 1.0), Eigen::Vector3d(x1, y0, 1.0),
                                     Eigen::Vector3d(x1, y1, 1.0), Eigen::Vector3d(x0, y1, 1.0)}) {
      const double d = hn_.dot(x);
      if (!(d * s_ > 0.0)) return false;
      d_min = std::min(d_min, std::abs(d));
      const double rx = (x.x() - cx_) * inv_fx_, ry = (x.y() - cy_) * inv_fy_;
      r_max = std::max(r_max, rx * rx + ry * ry + 1.0);
      scale = std::max(scale, std::abs(hn_.x() * x.x()) + std::abs(hn_.y() * x.y()) + std::abs(hn_.z()));
    }
    return d_min * d_min > 4e-12 * r_max && d_min > 1e-9 * scale && std::isfinite(s_ / d_min) &&
           std::isfinite(au_) && std::isfinite(av_);
  }
  /// Lift of image point x [px] without the checks, for points of a box where InFrontOnBox holds:
  /// the same arithmetic as Lift.
  Eigen::Vector2d LiftInFront(const Eigen::Vector2d& image) const {
    const Eigen::Vector3d x(image.x(), image.y(), 1.0);
    const double t = s_ / hn_.dot(x);
    return Eigen::Vector2d(au_ + t * hu_.dot(x), av_ + t * hv_.dot(x));
  }
  /// True when the lift is a homography (a perspective map: straight lines stay straight).
  bool exact() const { return homography_; }
  /// An upper bound of the plane area [m²] per image area [px²] over the image box [x0, x1]×[y0, y1]
  /// [px]. The lift is the homography with rows au·n + s·u, av·n + s·v, n (n = hn, u = hu, v = hv),
  /// whose Jacobian determinant is det / w(x)³ with det = s²·u·(v × n) and w(x) = n·x affine: on a
  /// box where w keeps the in-front sign its largest value is at a corner. +inf without a
  /// homography or when the box reaches pixels whose rays miss the plane.
  double MaxAreaPerPixel(double x0, double y0, double x1, double y1) const {
    constexpr double kNone = std::numeric_limits<double>::infinity();
    if (!homography_) return kNone;
    double w_min = kNone;
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(x0, y0, 1.0), Eigen::Vector3d(x1, y0, 1.0),
                                     Eigen::Vector3d(x1, y1, 1.0), Eigen::Vector3d(x0, y1, 1.0)}) {
      const double w = hn_.dot(x);
      if (!(w * s_ > 0.0)) return kNone;
      w_min = std::min(w_min, std::abs(w));
    }
    const double bound = s_ * s_ * std::abs(hu_.dot(hv_.cross(hn_))) / (w_min * w_min * w_min);
    return std::isfinite(bound) ? bound * (1.0 + 1e-9) : kNone;  // margin for rounding
  }
  /// The single-pixel drop thresholds of this plane (SinglePixelDrop::Label, from the same
  /// determinant as MaxAreaPerPixel, with a margin for rounding); never dropping without a
  /// homography or for a zero area filter.
  SinglePixelDrop::Label DropThresholds(double min_island_m2, double min_hole_m2) const {
    SinglePixelDrop::Label l;
    if (!homography_ || !(s_ != 0.0) || !std::isfinite(s_)) return l;
    const double sign = s_ > 0.0 ? 1.0 : -1.0;
    l.ax = sign * hn_.x();
    l.ay = sign * hn_.y();
    l.az = sign * hn_.z();
    l.half = 0.5 * (std::abs(l.ax) + std::abs(l.ay)) * (1.0 + 1e-9) + 1e-12 * std::abs(l.az);
    const double c = s_ * s_ * std::abs(hu_.dot(hv_.cross(hn_))) * (1.0 + 1e-6);
    auto threshold = [c](double min_area) {
      const double w = std::cbrt(c / min_area) * (1.0 + 1e-6);
      return min_area > 0.0 && std::isfinite(w) && w > 0.0 ? w : std::numeric_limits<double>::infinity();
    };
    if (!std::isfinite(l.ax + l.ay + l.az + c)) return SinglePixelDrop::Label{};
    l.island_w = threshold(min_island_m2);
    l.hole_w = threshold(min_hole_m2);
    auto k = [c](double min_area) {
      const double v = c / min_area * (1.0 + 1e-5);
      return min_area > 0.0 && std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
    };
    l.outer_k = k(std::min(min_island_m2, min_hole_m2));
    l.hole_k = k(min_hole_m2);
    return l;
  }
  const RayField& rays() const { return rays_; }

 private:
  const RayField& rays_;
  const Plane& plane_;
  const PlaneFrame& frame_;
  bool homography_ = false;
  double cx_ = 0.0, cy_ = 0.0, inv_fx_ = 1.0, inv_fy_ = 1.0;
  Eigen::Vector3d hn_, hu_, hv_;
  double au_ = 0.0, av_ = 0.0, s_ = 0.0;
};

}  // namespace facet::polygon::detail
