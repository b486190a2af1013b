// Concave outlines of organized clouds: the pixel-corner rings of the label grid lifted onto the
// planes along the viewing rays (outline.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "detail/label_contours.hpp"
#include "detail/outline_internal.hpp"
#include "facet/core/camera_fit.hpp"
#include "facet/polygon/simplify.hpp"

namespace facet::polygon::detail {
namespace {

using Span2 = std::span<const Eigen::Vector2d>;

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
std::optional<Eigen::Vector2d> LiftCorner(const RayField& rays, const CornerVertex& c, const Plane& plane,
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

// The rings of one region as views into the frame-wide image and lifted vertex arrays.
struct RegionRings {
  std::vector<Span2> image;  // image positions: containment tests and the simplification
  std::vector<Span2> plane;  // the same vertices lifted, in plane coordinates (empty when skipped)
  std::vector<char> outer;
  std::vector<char> skipped;       // below its area filter by its bounding box: not lifted, dropped
  std::vector<double> plane_area;  // |signed area| of the lifted rings [m²]
  bool mirrored = false;     // the lift reverses orientations (seen from behind the normal)
};

// Whether a ring is certainly below `min_area` [m²] on the plane: the lift of its image bounding
// box encloses the lifted ring (a lift maps the box's inside onto the inside of its image), and
// with a homography the box lifts to the quadrilateral of its lifted corners, so that
// quadrilateral's area bounds the ring's. The interpolated rays (no camera model) are only close
// to a perspective map: there the box must be below half the area. False when a corner does not lift.
bool CertainlyBelow(const CornerRings& traced, const CornerRing& ring, const PlaneLifter& lift, double min_area) {
  if (!(min_area > 0.0)) return false;
  std::int32_t x0 = traced.vertices[ring.first].x, x1 = x0, y0 = traced.vertices[ring.first].y, y1 = y0;
  for (std::uint32_t a = ring.first + 1; a < ring.first + ring.count; ++a) {
    const CornerVertex& c = traced.vertices[a];
    x0 = std::min(x0, c.x);
    x1 = std::max(x1, c.x);
    y0 = std::min(y0, c.y);
    y1 = std::max(y1, c.y);
  }
  // Corners of the box, each with its nearest pixel (only the interpolated rays need it).
  std::array<CornerVertex, 4> box{{{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}}};
  if (!lift.exact())
    for (CornerVertex& c : box) c.pixel = lift.rays().PixelNear(c.x, c.y);
  std::array<Eigen::Vector2d, 4> q;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto p = lift.Lift(box[k]);
    if (!p) return false;
    q[k] = *p;
  }
  const double area = std::abs(SignedArea(Span2(q.data(), q.size())));
  return area < (lift.exact() ? 1.0 : 0.5) * min_area;
}

// Lifts every ring of a region into `image` / `lifted` (frame-wide, indexed like the traced
// vertices), except rings certainly below their area filter (holes: min_hole_area_m2, outer
// rings: min_polygon_area_m2), which are marked skipped; false when a vertex cannot be lifted or
// orientations disagree.
bool LiftRings(const CornerRings& traced, const std::vector<std::uint32_t>& ring_ids, const PlaneLifter& lift,
               const std::array<std::int32_t, 4>& dropped_box, const OutlineConfig& config,
               std::vector<Eigen::Vector2d>& image, std::vector<Eigen::Vector2d>& lifted, RegionRings& out) {
  // Every ring lies in the bounding box of the region's outer rings: one bound of the area per
  // pixel over it lets most tiny rings (noise specks, dropouts) be skipped from their pixel area
  // alone, without lifting their box (CertainlyBelow). The box includes the single-pixel islands
  // dropped while tracing (`dropped_box`), so it is the box of every outer ring of the region.
  std::int32_t x0 = dropped_box[0], y0 = dropped_box[1], x1 = dropped_box[2], y1 = dropped_box[3];
  for (const std::uint32_t r : ring_ids) {
    const CornerRing& ring = traced.rings[r];
    if (!(ring.signed_area_px > 0.0)) continue;
    for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) {
      x0 = std::min(x0, traced.vertices[a].x);
      x1 = std::max(x1, traced.vertices[a].x);
      y0 = std::min(y0, traced.vertices[a].y);
      y1 = std::max(y1, traced.vertices[a].y);
    }
  }
  const double per_pixel = x0 <= x1 ? lift.MaxAreaPerPixel(x0 / double(kCornerScale), y0 / double(kCornerScale),
                                                           x1 / double(kCornerScale), y1 / double(kCornerScale))
                                    : std::numeric_limits<double>::infinity();
  const bool in_front = x0 <= x1 && lift.InFrontOnBox(x0 / double(kCornerScale), y0 / double(kCornerScale),
                                                     x1 / double(kCornerScale), y1 / double(kCornerScale));
  double largest = 0.0;
  for (const std::uint32_t r : ring_ids) {
    const CornerRing& ring = traced.rings[r];
    const bool outer = ring.signed_area_px > 0.0;
    const Span2 im(image.data() + ring.first, ring.count), pl(lifted.data() + ring.first, ring.count);
    out.outer.push_back(outer ? 1 : 0);
    const double min_area = outer ? config.min_polygon_area_m2 : config.min_hole_area_m2;
    const bool below = std::abs(ring.signed_area_px) * per_pixel < min_area || CertainlyBelow(traced, ring, lift, min_area);
    // A skipped hole's image is never read; a skipped outer ring's still decides which holes it holds.
    if (!below || outer)
      for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) image[a] = traced.vertices[a].Image();
    out.image.push_back(below && !outer ? Span2() : im);
    if (below) {
      out.plane.push_back({});
      out.skipped.push_back(1);
      out.plane_area.push_back(0.0);
      continue;
    }
    if (in_front) {  // every ring lies in the outer rings' box
      for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) lifted[a] = lift.LiftInFront(image[a]);
    } else {
      for (std::uint32_t a = ring.first; a < ring.first + ring.count; ++a) {
        const auto p = lift.Lift(traced.vertices[a]);
        if (!p) return false;
        lifted[a] = *p;
      }
    }
    const double area = SignedArea(pl);
    if (outer && ring.signed_area_px > largest) {
      largest = ring.signed_area_px;
      out.mirrored = area < 0.0;
    }
    out.plane.push_back(pl);
    out.skipped.push_back(0);
    out.plane_area.push_back(area);
  }
  if (largest == 0.0) {  // no outer ring lifted: every part is below the area filter (or none)
    for (std::size_t r = 0; r < out.plane.size(); ++r) out.skipped[r] = 1;
    return true;
  }
  // A perspective map keeps or mirrors every orientation: all lifted rings must agree.
  for (std::size_t r = 0; r < out.plane.size(); ++r) {
    if (out.skipped[r]) continue;
    if ((out.plane_area[r] > 0.0) != (static_cast<bool>(out.outer[r]) != out.mirrored)) return false;
    out.plane_area[r] = std::abs(out.plane_area[r]);
  }
  return true;
}

struct Part {
  std::size_t outer = 0;
  std::vector<std::size_t> holes;
};

// SignedArea(Pick(ring, idx, false)) without building the ring: the same terms in the same order.
double PickedSignedArea(Span2 ring, const std::vector<std::size_t>& idx) {
  const std::size_t n = idx.size();
  if (n < 3) return 0.0;
  double twice = 0.0;
  const Eigen::Vector2d o = ring[idx[0]];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = ring[idx[i]] - o;
    const Eigen::Vector2d b = ring[idx[i + 1]] - o;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

Ring2 Pick(Span2 ring, const std::vector<std::size_t>& idx, bool reverse) {
  Ring2 out;
  out.reserve(idx.size());
  for (const std::size_t k : idx) out.push_back(ring[k]);
  if (reverse) std::reverse(out.begin(), out.end());
  return out;
}

// Douglas–Peucker keeps ring vertices, so on convex stretches every chord cuts inside (a bias of
// about τ/2 along the boundary). Each simplified edge is refitted as the least-squares line of the
// original vertices it replaces, and each vertex moved to the intersection of its two lines when
// that is well conditioned and near the kept vertex.
Ring2 Refit(Span2 full, const std::vector<std::size_t>& idx, bool reverse) {
  const std::size_t m = idx.size(), n = full.size();
  std::vector<Eigen::Vector2d> lines(2 * m);  // each edge's line: centre, then direction
  const std::span<Eigen::Vector2d> centre(lines.data(), m), dir(lines.data() + m, m);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t a = idx[j], b = idx[(j + 1) % m] + (j + 1 == m ? n : 0);
    // One pass of sums, relative to the first vertex (no cancellation at large coordinates).
    const Eigen::Vector2d o = full[a];
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (std::size_t k = a; k <= b; ++k) {
      const Eigen::Vector2d d = full[k < n ? k : k - n] - o;
      sx += d.x();
      sy += d.y();
      sxx += d.x() * d.x();
      sxy += d.x() * d.y();
      syy += d.y() * d.y();
    }
    const double cnt = static_cast<double>(b - a + 1), mx = sx / cnt, my = sy / cnt;
    // Principal direction of the covariance [[p, q], [q, r]] without trigonometry: with
    // h = (p − r)/2 and s = √(h² + q²), (h + s, q) (or (q, s − h) when h < 0) is its eigenvector.
    const double h = 0.5 * ((sxx / cnt - mx * mx) - (syy / cnt - my * my)), q = sxy / cnt - mx * my;
    const double root = std::hypot(h, q);
    Eigen::Vector2d v = h >= 0.0 ? Eigen::Vector2d(h + root, q) : Eigen::Vector2d(q, root - h);
    const double len = v.norm();
    centre[j] = o + Eigen::Vector2d(mx, my);
    dir[j] = len > 0.0 ? Eigen::Vector2d(v / len) : Eigen::Vector2d(1.0, 0.0);
  }
  Ring2 out(m);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = (j + m - 1) % m;  // line i ends at vertex j, line j starts there
    const Eigen::Vector2d& kept = full[idx[j]];
    out[j] = kept;
    const double det = dir[i].x() * dir[j].y() - dir[i].y() * dir[j].x();
    if (std::abs(det) < 0.1) continue;  // nearly parallel: keep the vertex
    const Eigen::Vector2d w = centre[j] - centre[i];
    const double t = (w.x() * dir[j].y() - w.y() * dir[j].x()) / det;
    const Eigen::Vector2d x = centre[i] + t * dir[i];
    const double reach = 0.25 * std::min((full[idx[i]] - kept).norm(), (full[idx[(j + 1) % m]] - kept).norm());
    if ((x - kept).norm() <= reach) out[j] = x;
  }
  if (reverse) std::reverse(out.begin(), out.end());
  return out;
}

// Moves every edge of every ring of `p` by δ to its right (away from the polygon's material: outer
// rings are counter-clockwise, holes clockwise), δ chosen so that the area becomes `area` (two
// Newton steps on A(δ) ≈ A + δ·perimeter). Vertices move along their corners' miters; a corner
// sharper than about 130° keeps its vertex.
Polygon2 CalibrateArea(Polygon2 p, double area) {
  auto rings = [&](auto&& fn) {
    fn(p.outer);
    for (Ring2& h : p.holes) fn(h);
  };
  for (int step = 0; step < 2; ++step) {
    double perimeter = 0.0;
    rings([&](Ring2& r) {
      for (std::size_t i = 0; i < r.size(); ++i) perimeter += (r[(i + 1) % r.size()] - r[i]).norm();
    });
    if (!(perimeter > 0.0)) break;
    const double delta = (area - Area(p)) / perimeter;
    rings([&](Ring2& r) {
      const std::size_t n = r.size();
      Ring2 moved(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d d1 = (r[i] - r[(i + n - 1) % n]).normalized(), d2 = (r[(i + 1) % n] - r[i]).normalized();
        const Eigen::Vector2d r1(d1.y(), -d1.x()), r2(d2.y(), -d2.x());
        const double c = 1.0 + r1.dot(r2);
        moved[i] = c > 0.1 ? Eigen::Vector2d(r[i] + delta * (r1 + r2) / c) : r[i];
      }
      r = std::move(moved);
    });
  }
  return p;
}

// The ring vertex where each edge of a candidate polygon's ring starts: edge e of a ring picked
// by `idx` (reversed when `reverse`: its edge e is the picked ring's edge m − 2 − e mod m).
std::size_t EdgeStart(const std::vector<std::size_t>& idx, std::size_t e, bool reverse) {
  const std::size_t m = idx.size();
  return idx[reverse ? (2 * m - 2 - e) % m : e];
}

// Douglas–Peucker in the image (τ [px]) until the lifted polygon is valid (a perspective map
// keeps simplicity, so the image polygon is valid with it) and its area within max_area_change of
// the unsimplified `area`: the refitted one where it qualifies, else the refitted one with its
// area calibrated (CalibrateArea), else the one on the kept vertices. When none qualifies and a
// candidate has edges that cross (a shortcut across a narrow neck or a hole), only the pieces of
// those edges are split further (RingSimplifier::Split), up to kRepairRounds times, at the same τ:
// every other edge keeps the sensor model's τ. Otherwise τ is halved for the whole polygon.
bool SimplifyPart(const RegionRings& rr, const Part& part, double area, double tolerance, const OutlineConfig& config,
                  Polygon2& result, double& used) {
  constexpr int kRepairRounds = 16;
  std::vector<std::size_t> rings{part.outer};
  rings.insert(rings.end(), part.holes.begin(), part.holes.end());
  const auto qualifies = [&](const Polygon2& p) {
    return std::abs(Area(p) - area) <= config.max_area_change * area && IsValid(p);
  };
  // One simplifier per ring: each halving of τ continues the previous Douglas–Peucker recursion.
  std::vector<RingSimplifier> simplifiers;
  simplifiers.reserve(rings.size());
  for (const std::size_t r : rings) simplifiers.emplace_back(rr.image[r]);
  std::vector<std::vector<std::size_t>> idx(rings.size());
  std::vector<std::size_t> kept_rings;  // candidate ring k (0 outer, then surviving holes) → j
  kept_rings.reserve(rings.size());
  for (double tol = tolerance; tol > 1e-3; tol *= 0.5) {
    for (int round = 0; round <= kRepairRounds; ++round) {
      Polygon2 lifted, refit;
      kept_rings.clear();
      bool ok = true;
      for (std::size_t j = 0; j < rings.size() && ok; ++j) {
        idx[j] = simplifiers[j].Indices(tol);
        const std::size_t m = idx[j].size();
        const double a = PickedSignedArea(rr.image[rings[j]], idx[j]);
        if (j == 0) {
          ok = m >= 3 && a > 0.0;
          if (!ok) break;
          refit.outer = Refit(rr.plane[rings[j]], idx[j], rr.mirrored);
        } else if (m >= 3 && a < 0.0) {  // a hole that collapses is dropped
          refit.holes.push_back(Refit(rr.plane[rings[j]], idx[j], rr.mirrored));
        } else {
          continue;
        }
        kept_rings.push_back(j);
      }
      if (!ok) break;
      // The polygon on the kept vertices, the last candidate: built only when it is tried.
      const auto pick_lifted = [&] {
        for (std::size_t k = 0; k < kept_rings.size(); ++k)
          (k == 0 ? lifted.outer : lifted.holes.emplace_back()) =
              Pick(rr.plane[rings[kept_rings[k]]], idx[kept_rings[k]], rr.mirrored);
      };
      Polygon2 calibrated;
      if (qualifies(refit)) {
        result = std::move(refit);
      } else if (calibrated = CalibrateArea(refit, area); qualifies(calibrated)) {
        result = std::move(calibrated);
      } else if (pick_lifted(); qualifies(lifted)) {
        result = std::move(lifted);
      } else {
        if (round == kRepairRounds) break;
        // Crossing edges of the kept vertices' polygon (in the image), else of the refitted or
        // calibrated one (in the plane, possibly mirrored).
        bool reverse = false;
        Polygon2 image;
        for (std::size_t k = 0; k < kept_rings.size(); ++k)
          (k == 0 ? image.outer : image.holes.emplace_back()) =
              Pick(rr.image[rings[kept_rings[k]]], idx[kept_rings[k]], false);
        std::vector<EdgeRef> crossing = CrossingEdges(image);
        if (crossing.empty()) {
          reverse = rr.mirrored;
          crossing = CrossingEdges(refit);
          if (crossing.empty()) crossing = CrossingEdges(calibrated);
        }
        bool split = false;
        for (const EdgeRef& e : crossing) {
          const std::size_t j = kept_rings[e.ring];
          split = simplifiers[j].Split(EdgeStart(idx[j], e.edge, reverse)) || split;
        }
        if (!split) break;
        continue;
      }
      used = tol;
      return true;
    }
  }
  Polygon2 full;
  for (std::size_t j = 0; j < rings.size(); ++j) {
    Ring2 r(rr.plane[rings[j]].begin(), rr.plane[rings[j]].end());
    if (rr.mirrored) std::reverse(r.begin(), r.end());
    (j == 0 ? full.outer : full.holes.emplace_back()) = std::move(r);
  }
  if (!IsValid(full)) return false;
  result = std::move(full);
  used = 0.0;
  return true;
}

// The sensor model's τ [px] for one part (NoiseTolerancePixels), at the centroid of its lifted
// outer ring's vertices, with the mean pixel footprint of that ring (√(area on the plane / area
// in pixels)).
double PartTolerance(const RegionRings& rr, const Part& part, double outer_area_px, const Plane& plane,
                     const PlaneFrame& frame, const Eigen::Vector3d& origin, const OutlineConfig& config) {
  const Span2 ring = rr.plane[part.outer];
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& x : ring) mean += x;
  mean /= static_cast<double>(std::max<std::size_t>(ring.size(), 1));
  const Eigen::Vector3d ray = frame.ToWorld(mean) - origin;
  const double range = ray.norm();
  const double cos_incidence = range > 0.0 ? std::abs(plane.normal.dot(ray)) / range : 1.0;
  const double footprint = outer_area_px > 0.0 ? std::sqrt(rr.plane_area[part.outer] / outer_area_px) : 0.0;
  return NoiseTolerancePixels(range, cos_incidence, footprint, config);
}

// The polygons of one region; false when its rings do not lift to valid polygons.
bool BuildRegion(const CornerRings& traced, const std::vector<std::uint32_t>& ring_ids, const RayField& rays,
                 const Plane& plane, const PlaneFrame& frame, const OutlineConfig& config,
                 std::vector<Eigen::Vector2d>& image, std::vector<Eigen::Vector2d>& lifted, RegionOutline& region) {
  RegionRings rr;
  const PlaneLifter lift(rays, plane, frame);
  const std::array<std::int32_t, 4>& dropped_box = region.plane_id < traced.dropped_island_box.size()
                                                       ? traced.dropped_island_box[region.plane_id]
                                                       : kEmptyCornerBox;
  if (!LiftRings(traced, ring_ids, lift, dropped_box, config, image, lifted, rr)) return false;
  // Smallest first: a hole belongs to the smallest outer ring around it. The keys are sorted as
  // (pixel area, ring) pairs (the same order as comparing through the rings, without the lookups).
  std::vector<std::pair<double, std::size_t>> keys;
  for (std::size_t r = 0; r < rr.image.size(); ++r)
    if (rr.outer[r]) keys.emplace_back(traced.rings[ring_ids[r]].signed_area_px, r);
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> outers(keys.size());
  for (std::size_t o = 0; o < keys.size(); ++o) outers[o] = keys[o].second;
  std::vector<Part> parts(outers.size());
  std::vector<Eigen::AlignedBox2d> boxes(outers.size());  // image bounding boxes: most tests end there
  for (std::size_t o = 0; o < outers.size(); ++o) {
    parts[o].outer = outers[o];
    for (const Eigen::Vector2d& x : rr.image[outers[o]]) boxes[o].extend(x);
  }
  for (std::size_t r = 0; r < rr.image.size(); ++r) {
    if (rr.outer[r] || rr.skipped[r] || rr.plane_area[r] < config.min_hole_area_m2) continue;
    // Rings never touch: one vertex decides (a hole of a skipped outer ring is dropped with it).
    const Eigen::Vector2d& probe = rr.image[r][0];
    for (std::size_t o = 0; o < outers.size(); ++o)
      if (boxes[o].contains(probe) && PointInRing(rr.image[outers[o]], probe)) {
        parts[o].holes.push_back(r);
        break;
      }
  }
  // Each polygon with its area: the sort below compares areas, computed once each (the same
  // comparisons as through Area, so the same order).
  std::vector<std::pair<double, Polygon2>> polygons;
  bool any = false;
  for (const Part& part : parts) {
    any = true;
    if (rr.skipped[part.outer]) continue;
    double area = rr.plane_area[part.outer];
    for (const std::size_t h : part.holes) area -= rr.plane_area[h];
    if (area < config.min_polygon_area_m2) continue;
    Polygon2 p;
    double used = 0.0;
    const double tolerance =
        config.noise_tolerance ? PartTolerance(rr, part, traced.rings[ring_ids[part.outer]].signed_area_px, plane,
                                               frame, rays.origin(), config)
                               : config.simplify_pixels;
    if (!SimplifyPart(rr, part, area, tolerance, config, p, used)) return false;
    region.tolerance = std::max(region.tolerance, used);
    const double kept_area = Area(p);
    polygons.emplace_back(kept_area, std::move(p));
  }
  std::sort(polygons.begin(), polygons.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (auto& entry : polygons)
    region.polygons.push_back({region.plane_id, plane, frame, std::move(entry.second)});
  if (any && region.polygons.empty()) region.status = OutlineStatus::kTooSmall;
  return true;
}

}  // namespace

void OutlineOrganized(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                      const std::vector<Plane>& planes, const OutlineConfig& config,
                      std::vector<RegionOutline>& regions) {
  const RayField rays(cloud);
  // Single-pixel rings whose pixel square certainly lifts to less than their area filter
  // (min_polygon_area_m2 for an isolated pixel, min_hole_area_m2 for a one-pixel hole) are dropped
  // while tracing, never walked, lifted or sorted (SinglePixelDrop, bound at the pixel itself):
  // they would be dropped by that filter later (skipped by LiftRings, or lifted and then below it).
  // Noisy frames have thousands of them (the sim Kinect room: 1 994 of its 2 522 rings).
  SinglePixelDrop drop;
  drop.labels.resize(planes.size() + 1);
  for (std::size_t k = 1; k <= planes.size(); ++k) {
    if (regions[k - 1].status != OutlineStatus::kOk) continue;
    const PlaneFrame frame = PlaneFrame::Of(planes[k - 1]);
    const PlaneLifter lift(rays, planes[k - 1], frame);
    drop.labels[k] = lift.DropThresholds(config.min_polygon_area_m2, config.min_hole_area_m2);
  }
  const CornerRings traced = TraceCornerRings(labels, cloud.width, cloud.height, &drop);
  std::vector<std::vector<std::uint32_t>> by_label(planes.size() + 1);
  for (std::uint32_t r = 0; r < traced.rings.size(); ++r) {
    if (traced.rings[r].label > planes.size())  // statistics given for other labels
      throw std::invalid_argument("ExtractOutlines: label " + std::to_string(traced.rings[r].label) +
                                  " exceeds the " + std::to_string(planes.size()) + " planes");
    by_label[traced.rings[r].label].push_back(r);
  }
  std::vector<Eigen::Vector2d> image(traced.vertices.size()), lifted(traced.vertices.size());
  for (std::size_t k = 1; k <= planes.size(); ++k) {
    RegionOutline& region = regions[k - 1];
    if (region.status != OutlineStatus::kOk) continue;
    if (by_label[k].empty()) {  // every ring (if any) dropped while tracing: all below the area filter
      if (traced.dropped[k] > 0) region.status = OutlineStatus::kTooSmall;
      continue;
    }
    const Plane& plane = planes[k - 1];
    const PlaneFrame frame = PlaneFrame::Of(plane);
    if (!BuildRegion(traced, by_label[k], rays, plane, frame, config, image, lifted, region)) {
      region.polygons.clear();
      region.tolerance = 0.0;
      region.status = OutlineStatus::kOk;
      region.used_grid_fallback = true;
    }
  }
}

}  // namespace facet::polygon::detail
