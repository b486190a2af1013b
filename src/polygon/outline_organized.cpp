// Concave outlines of organized clouds: label-grid contours lifted onto the planes along the
// viewing rays (outline.hpp).
#include <algorithm>
#include <cmath>
#include <optional>

#include "detail/label_contours.hpp"
#include "detail/outline_internal.hpp"
#include "facet/polygon/simplify.hpp"

namespace facet::polygon::detail {
namespace {

// The viewing ray through an image position, from the camera model or the pixels' points.
class RayField {
 public:
  explicit RayField(const PointCloud& cloud) : cloud_(cloud), origin_(cloud.sensor_pose.translation) {
    const auto& k = cloud.intrinsics;
    if (k && k->width == cloud.width && k->height == cloud.height && k->fx > 0.0 && k->fy > 0.0) intrinsics_ = *k;
  }

  /// Direction of the ray through vertex `v` (not normalised); nullopt when unknown.
  std::optional<Eigen::Vector3d> Direction(const ContourVertex& v) const {
    if (intrinsics_) {
      const Eigen::Vector2d x = ImagePosition(v, cloud_.width);
      return cloud_.sensor_pose.rotation * intrinsics_->RayThroughPixel(x.x(), x.y());
    }
    const int fu = static_cast<int>(v.pixel % cloud_.width), fv = static_cast<int>(v.pixel / cloud_.width);
    if (v.corner()) {  // the mean direction of the cell's valid pixels
      const Eigen::Vector2d x = ImagePosition(v, cloud_.width);
      const int su = x.x() > fu ? 1 : -1, sv = x.y() > fv ? 1 : -1;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (const auto& [du, dv] : {std::pair{0, 0}, std::pair{su, 0}, std::pair{0, sv}, std::pair{su, sv}})
        if (const auto d = PixelDirection(fu + du, fv + dv)) {
          sum += *d;
          ++n;
        }
      if (n == 0) return std::nullopt;
      return sum / n;
    }
    const auto f = PixelDirection(fu, fv);
    if (!f) return std::nullopt;
    const Eigen::Vector2i g = OtherPixel(v, cloud_.width);
    if (const auto gd = PixelDirection(g.x(), g.y())) return (*f + *gd) * 0.5;
    // G unknown: extrapolate half a pixel from F and the pixel opposite G.
    const Eigen::Vector2i f_px(static_cast<int>(v.pixel % cloud_.width), static_cast<int>(v.pixel / cloud_.width));
    const Eigen::Vector2i opposite = 2 * f_px - g;
    if (const auto od = PixelDirection(opposite.x(), opposite.y())) return *f + 0.5 * (*f - *od);
    return f;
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
  std::optional<CameraIntrinsics> intrinsics_;
};

// Ray–plane intersection in plane coordinates; nullopt for rays (nearly) parallel to the plane or
// meeting it behind the sensor.
std::optional<Eigen::Vector2d> Lift(const RayField& rays, const ContourVertex& v, const Plane& plane,
                                    const PlaneFrame& frame) {
  const auto dir = rays.Direction(v);
  if (!dir) return std::nullopt;
  const double denom = plane.normal.dot(*dir);
  if (std::abs(denom) <= 1e-6 * dir->norm()) return std::nullopt;
  const double t = -plane.SignedDistance(rays.origin()) / denom;
  if (!(t > 0.0) || !std::isfinite(t)) return std::nullopt;
  return frame.ToPlane(rays.origin() + t * *dir);
}

struct RegionRings {
  std::vector<Ring2> image;  // image positions: exact containment tests and the simplification
  std::vector<Ring2> plane;  // the same vertices lifted, in plane coordinates
  std::vector<char> outer;
  bool mirrored = false;     // the lift reverses orientations (seen from behind the normal)
};

// Lifts every ring of a region; false when a vertex cannot be lifted or orientations disagree.
bool LiftRings(const std::vector<const ContourRing*>& rings, const RayField& rays, const PointCloud& cloud,
               const Plane& plane, const PlaneFrame& frame, RegionRings& out) {
  double largest = 0.0;
  for (const ContourRing* ring : rings) {
    Ring2 image, lifted;
    for (const ContourVertex& v : RemoveCollinearVertices(ring->vertices, cloud.width)) {
      const auto p = Lift(rays, v, plane, frame);
      if (!p) return false;
      image.push_back(ImagePosition(v, cloud.width));
      lifted.push_back(*p);
    }
    const bool outer = ring->signed_area_px > 0.0;
    if (outer && ring->signed_area_px > largest) {
      largest = ring->signed_area_px;
      out.mirrored = SignedArea(lifted) < 0.0;
    }
    out.image.push_back(std::move(image));
    out.plane.push_back(std::move(lifted));
    out.outer.push_back(outer ? 1 : 0);
  }
  if (largest == 0.0) return false;
  // A perspective map keeps or mirrors every orientation: all rings must agree.
  for (std::size_t r = 0; r < out.plane.size(); ++r)
    if ((SignedArea(out.plane[r]) > 0.0) != (static_cast<bool>(out.outer[r]) != out.mirrored)) return false;
  return true;
}

struct Part {
  std::size_t outer = 0;
  std::vector<std::size_t> holes;
};

Ring2 Pick(const Ring2& ring, const std::vector<std::size_t>& idx, bool reverse) {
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
Ring2 Refit(const Ring2& full, const std::vector<std::size_t>& idx) {
  const std::size_t m = idx.size(), n = full.size();
  std::vector<Eigen::Vector2d> centre(m), dir(m);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t a = idx[j], b = idx[(j + 1) % m] + (j + 1 == m ? n : 0);
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (std::size_t k = a; k <= b; ++k) c += full[k % n];
    c /= static_cast<double>(b - a + 1);
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (std::size_t k = a; k <= b; ++k) cov += (full[k % n] - c) * (full[k % n] - c).transpose();
    // Principal direction of the symmetric 2×2 covariance.
    const double angle = 0.5 * std::atan2(2.0 * cov(0, 1), cov(0, 0) - cov(1, 1));
    centre[j] = c;
    dir[j] = Eigen::Vector2d(std::cos(angle), std::sin(angle));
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
  return out;
}

// Douglas–Peucker in the image (τ [px]), halving τ until image and lifted polygons are valid.
bool SimplifyPart(const RegionRings& rr, const Part& part, double tolerance_px, Polygon2& result, double& used) {
  std::vector<std::size_t> rings{part.outer};
  rings.insert(rings.end(), part.holes.begin(), part.holes.end());
  for (double tol = tolerance_px; tol > 1e-3; tol *= 0.5) {
    Polygon2 image, lifted;
    bool ok = true;
    for (std::size_t j = 0; j < rings.size() && ok; ++j) {
      const std::vector<std::size_t> idx = SimplifyRingIndices(rr.image[rings[j]], tol);
      Ring2 im = Pick(rr.image[rings[j]], idx, false);
      const double a = SignedArea(im);
      if (j == 0) {
        ok = im.size() >= 3 && a > 0.0;
        image.outer = std::move(im);
        lifted.outer = Pick(rr.plane[rings[j]], idx, rr.mirrored);
      } else if (im.size() >= 3 && a < 0.0) {  // a hole that collapses is dropped
        image.holes.push_back(std::move(im));
        lifted.holes.push_back(Pick(rr.plane[rings[j]], idx, rr.mirrored));
      }
    }
    if (ok && IsValid(image) && IsValid(lifted)) {
      // Unbiased vertices where they keep the polygon valid.
      Polygon2 refit;
      refit.outer = Refit(rr.plane[rings[0]], SimplifyRingIndices(rr.image[rings[0]], tol));
      if (rr.mirrored) std::reverse(refit.outer.begin(), refit.outer.end());
      for (std::size_t j = 1; j < rings.size(); ++j) {
        const std::vector<std::size_t> idx = SimplifyRingIndices(rr.image[rings[j]], tol);
        const Ring2 im = Pick(rr.image[rings[j]], idx, false);
        if (im.size() < 3 || !(SignedArea(im) < 0.0)) continue;
        refit.holes.push_back(Refit(rr.plane[rings[j]], idx));
        if (rr.mirrored) std::reverse(refit.holes.back().begin(), refit.holes.back().end());
      }
      result = IsValid(refit) ? std::move(refit) : std::move(lifted);
      used = tol;
      return true;
    }
  }
  Polygon2 full;
  for (std::size_t j = 0; j < rings.size(); ++j) {
    Ring2 r = rr.plane[rings[j]];
    if (rr.mirrored) std::reverse(r.begin(), r.end());
    (j == 0 ? full.outer : full.holes.emplace_back()) = std::move(r);
  }
  if (!IsValid(full)) return false;
  result = std::move(full);
  used = 0.0;
  return true;
}

// The polygons of one region; false when its rings do not lift to valid polygons.
bool BuildRegion(const std::vector<const ContourRing*>& rings, const RayField& rays, const PointCloud& cloud,
                 const Plane& plane, const PlaneFrame& frame, const OutlineConfig& config, RegionOutline& region) {
  RegionRings rr;
  if (!LiftRings(rings, rays, cloud, plane, frame, rr)) return false;
  std::vector<std::size_t> outers;
  for (std::size_t r = 0; r < rr.image.size(); ++r)
    if (rr.outer[r]) outers.push_back(r);
  std::sort(outers.begin(), outers.end(), [&](std::size_t a, std::size_t b) {
    return SignedArea(rr.image[a]) < SignedArea(rr.image[b]);
  });
  std::vector<Part> parts(outers.size());
  for (std::size_t o = 0; o < outers.size(); ++o) parts[o].outer = outers[o];
  for (std::size_t r = 0; r < rr.image.size(); ++r) {
    if (rr.outer[r] || std::abs(SignedArea(rr.plane[r])) < config.min_hole_area_m2) continue;
    // The smallest outer ring around the hole (rings never touch: one vertex decides).
    for (std::size_t o = 0; o < outers.size(); ++o)
      if (PointInRing(rr.image[outers[o]], rr.image[r][0])) {
        parts[o].holes.push_back(r);
        break;
      }
  }
  std::vector<Polygon2> polygons;
  bool any = false;
  for (const Part& part : parts) {
    double area = std::abs(SignedArea(rr.plane[part.outer]));
    for (const std::size_t h : part.holes) area -= std::abs(SignedArea(rr.plane[h]));
    any = true;
    if (area < config.min_polygon_area_m2) continue;
    Polygon2 p;
    double used = 0.0;
    if (!SimplifyPart(rr, part, config.simplify_pixels, p, used)) return false;
    region.tolerance = std::max(region.tolerance, used);
    polygons.push_back(std::move(p));
  }
  std::sort(polygons.begin(), polygons.end(), [](const Polygon2& a, const Polygon2& b) { return Area(a) > Area(b); });
  for (Polygon2& p : polygons) region.polygons.push_back({region.plane_id, plane, frame, std::move(p)});
  if (any && region.polygons.empty()) region.status = OutlineStatus::kTooSmall;
  return true;
}

}  // namespace

void OutlineOrganized(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                      const std::vector<Plane>& planes, const OutlineConfig& config,
                      std::vector<RegionOutline>& regions) {
  const std::vector<ContourRing> rings = TraceLabelContours(labels, cloud.width, cloud.height);
  std::vector<std::vector<const ContourRing*>> by_label(planes.size() + 1);
  for (const ContourRing& ring : rings) by_label[ring.label].push_back(&ring);
  const RayField rays(cloud);
  for (std::size_t k = 1; k <= planes.size(); ++k) {
    RegionOutline& region = regions[k - 1];
    if (by_label[k].empty() || region.status != OutlineStatus::kOk) continue;
    const Plane& plane = planes[k - 1];
    const PlaneFrame frame = PlaneFrame::Of(plane);
    if (!BuildRegion(by_label[k], rays, cloud, plane, frame, config, region)) {
      region.polygons.clear();
      region.tolerance = 0.0;
      region.status = OutlineStatus::kOk;
      region.used_grid_fallback = true;
    }
  }
}

}  // namespace facet::polygon::detail
