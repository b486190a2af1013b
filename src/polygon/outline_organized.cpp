// Concave outlines of organized clouds: label-grid contours lifted onto the planes along the
// viewing rays (outline.hpp).
#include <algorithm>
#include <cmath>
#include <optional>

#include "detail/label_contours.hpp"
#include "detail/outline_internal.hpp"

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
    const auto f = PixelDirection(static_cast<int>(v.pixel % cloud_.width), static_cast<int>(v.pixel / cloud_.width));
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

struct LiftedRing {
  Ring2 image;  // image positions (for exact containment tests)
  Ring2 plane;  // plane coordinates
  std::size_t raw_count = 0;
  bool outer = false;
};

// Builds the raw polygons of one region; false when a ring cannot be lifted consistently.
bool BuildRegion(const std::vector<const ContourRing*>& rings, const RayField& rays, const PointCloud& cloud,
                 const Plane& plane, const PlaneFrame& frame, std::vector<RawPolygon>& out) {
  std::vector<LiftedRing> lifted;
  for (const ContourRing* ring : rings) {
    LiftedRing lr;
    lr.outer = ring->signed_area_px > 0.0;
    lr.raw_count = ring->vertices.size();
    for (const ContourVertex& v : RemoveCollinearVertices(ring->vertices, cloud.width)) {
      const auto p = Lift(rays, v, plane, frame);
      if (!p) return false;
      lr.image.push_back(ImagePosition(v, cloud.width));
      lr.plane.push_back(*p);
    }
    lifted.push_back(std::move(lr));
  }
  // The ray map is a perspective map of the image onto the plane: it keeps or mirrors every
  // orientation; decide by the largest outer ring, then require all rings to agree.
  const auto largest = std::max_element(lifted.begin(), lifted.end(), [](const LiftedRing& a, const LiftedRing& b) {
    return (a.outer ? std::abs(SignedArea(a.image)) : 0.0) < (b.outer ? std::abs(SignedArea(b.image)) : 0.0);
  });
  if (largest == lifted.end() || !largest->outer) return false;
  const bool mirrored = SignedArea(largest->plane) < 0.0;
  for (LiftedRing& lr : lifted) {
    if (mirrored) std::reverse(lr.plane.begin(), lr.plane.end());
    if ((SignedArea(lr.plane) > 0.0) != lr.outer) return false;
  }
  std::vector<std::size_t> outers;
  for (std::size_t r = 0; r < lifted.size(); ++r)
    if (lifted[r].outer) outers.push_back(r);
  std::sort(outers.begin(), outers.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(SignedArea(lifted[a].image)) < std::abs(SignedArea(lifted[b].image));
  });
  std::vector<RawPolygon> polys(outers.size());
  for (std::size_t o = 0; o < outers.size(); ++o) {
    const LiftedRing& lr = lifted[outers[o]];
    polys[o].polygon.outer = lr.plane;
    double perimeter = 0.0;
    for (std::size_t k = 0; k < lr.plane.size(); ++k) perimeter += (lr.plane[(k + 1) % lr.plane.size()] - lr.plane[k]).norm();
    polys[o].spacing_m = perimeter / static_cast<double>(std::max<std::size_t>(lr.raw_count, 1));
  }
  for (const LiftedRing& lr : lifted) {
    if (lr.outer) continue;
    // The smallest outer ring around the hole (rings never touch: one vertex decides).
    for (std::size_t o = 0; o < outers.size(); ++o) {
      if (PointInRing(lifted[outers[o]].image, lr.image[0])) {
        polys[o].polygon.holes.push_back(lr.plane);
        break;
      }
    }
  }
  for (RawPolygon& p : polys) {
    if (!IsValid(p.polygon)) return false;
    out.push_back(std::move(p));
  }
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
    std::vector<RawPolygon> raw;
    if (!BuildRegion(by_label[k], rays, cloud, plane, frame, raw)) {
      region.used_grid_fallback = true;
      continue;
    }
    FinishedPolygons done = FinishPolygons(std::move(raw), region.rms_plane_distance_m, config);
    region.tolerance_m = done.tolerance_m;
    if (done.all_too_small) region.status = OutlineStatus::kTooSmall;
    for (Polygon2& p : done.polygons)
      region.polygons.push_back({static_cast<std::uint32_t>(k), plane, frame, std::move(p)});
  }
}

}  // namespace facet::polygon::detail
