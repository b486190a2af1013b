// ExtractOutlines: per-region statistics, method dispatch, degenerate regions (outline.hpp).
#include "facet/polygon/outline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "detail/outline_internal.hpp"
#include "facet/core/validate.hpp"
#include "facet/polygon/convex_hull.hpp"

namespace facet::polygon {
namespace {

bool UsablePlane(const Plane& plane) {
  return plane.normal.allFinite() && std::isfinite(plane.d) && std::abs(plane.normal.norm() - 1.0) < 1e-6;
}

std::vector<Eigen::Vector2d> RegionPoints(const PointCloud& cloud, const std::vector<std::size_t>& idx,
                                          const PlaneFrame& frame) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(idx.size());
  for (const std::size_t i : idx) pts.push_back(frame.ToPlane(cloud.points[i].cast<double>()));
  return pts;
}

void FromPointSet(const PointCloud& cloud, const std::vector<std::size_t>& idx, const Plane& plane,
                  const OutlineConfig& config, std::uint32_t label, RegionOutline& region) {
  const PlaneFrame frame = PlaneFrame::Of(plane);
  const std::vector<Eigen::Vector2d> pts = RegionPoints(cloud, idx, frame);
  std::vector<Polygon2> polygons;
  if (config.method == OutlineMethod::kConvex) {
    ConvexHullResult hull = GrahamScan(pts);
    if (hull.status != HullStatus::kOk) {
      region.status = hull.status == HullStatus::kCollinear ? OutlineStatus::kCollinear : OutlineStatus::kTooFewPoints;
      return;
    }
    Polygon2 p{std::move(hull.hull), {}};
    if (!IsValid(p)) {
      region.status = OutlineStatus::kCollinear;
      return;
    }
    if (Area(p) < config.min_polygon_area_m2) {
      region.status = OutlineStatus::kTooSmall;
      return;
    }
    polygons.push_back(std::move(p));
  } else {
    PointSetOutline o = OutlinePointSet(pts, config, region.rms_plane_distance_m);
    region.tolerance = o.cell_m * config.simplify_pixels;
    if (o.status != OutlineStatus::kOk) {
      region.status = o.status;
      return;
    }
    polygons = std::move(o.polygons);
  }
  for (Polygon2& p : polygons) region.polygons.push_back({label, plane, frame, std::move(p)});
}

// The regions that need their point sets (convex, unorganized, traced rings invalid), outlined
// from them, one task per region when `par` allows.
void OutlineFromPoints(const PointCloud& cloud, const std::vector<std::uint32_t>& usable,
                       const std::vector<Plane>& planes, const std::vector<std::size_t>& count,
                       const OutlineConfig& config, bool trace, const detail::Parallel& par,
                       std::vector<RegionOutline>& regions) {
  const std::size_t k_max = planes.size();
  std::vector<char> wanted(k_max + 1, 0);
  std::vector<std::size_t> labels;
  for (std::size_t k = 1; k <= k_max; ++k) {
    const RegionOutline& region = regions[k - 1];
    wanted[k] = region.status == OutlineStatus::kOk && (!trace || region.used_grid_fallback) ? 1 : 0;
    if (wanted[k]) labels.push_back(k);
  }
  if (labels.empty()) return;
  std::vector<std::vector<std::size_t>> members(k_max + 1);
  for (const std::size_t k : labels) members[k].reserve(count[k]);
  for (std::size_t i = 0; i < usable.size(); ++i) {
    if (usable[i] > k_max)  // statistics not of these labels
      throw std::invalid_argument("ExtractOutlines: label " + std::to_string(usable[i]) +
                                  " exceeds the planes");
    if (wanted[usable[i]]) members[usable[i]].push_back(i);
  }
  detail::ForEachIndex(par, labels.size(), [&](std::size_t j) {
    const std::size_t k = labels[j];
    FromPointSet(cloud, members[k], planes[k - 1], config, static_cast<std::uint32_t>(k), regions[k - 1]);
  });
}

// Both methods with config.threads (a function apart, so that no lambda's name holds
// ExtractOutlines: the profiles toggle on that name).
void OutlineRegions(const PointCloud& cloud, const std::vector<std::uint32_t>& usable,
                    const std::vector<Plane>& planes, const std::vector<std::size_t>& count,
                    const OutlineConfig& config, bool trace, std::vector<RegionOutline>& regions) {
  detail::RunWithThreads(config.threads, [&](const detail::Parallel& par) {
    if (trace) detail::OutlineOrganized(cloud, usable, planes, config, par, regions);
    OutlineFromPoints(cloud, usable, planes, count, config, trace, par, regions);
  });
}

}  // namespace

void Validate(const OutlineConfig& c) {
  RequireConfig("OutlineConfig", c.footprint_pixels > 0.0, "footprint_pixels", c.footprint_pixels, "> 0");
  RequireConfig("OutlineConfig", c.max_simplify_pixels >= c.footprint_pixels, "max_simplify_pixels",
                c.max_simplify_pixels, ">= footprint_pixels");
  facet::Validate(c.noise);
  RequireConfig("OutlineConfig", c.simplify_pixels >= 0.0, "simplify_pixels", c.simplify_pixels, ">= 0");
  RequireConfig("OutlineConfig", c.max_area_change >= 0.0, "max_area_change", c.max_area_change, ">= 0");
  RequireConfig("OutlineConfig", c.simplify_sigmas >= 0.0, "simplify_sigmas", c.simplify_sigmas, ">= 0");
  RequireConfig("OutlineConfig", c.min_tolerance_m >= 0.0, "min_tolerance_m", c.min_tolerance_m, ">= 0");
  RequireConfig("OutlineConfig", c.min_polygon_area_m2 >= 0.0, "min_polygon_area_m2", c.min_polygon_area_m2,
                ">= 0");
  RequireConfig("OutlineConfig", c.min_hole_area_m2 >= 0.0, "min_hole_area_m2", c.min_hole_area_m2, ">= 0");
  RequireConfig("OutlineConfig", c.grid_cell_factor >= 1.0, "grid_cell_factor", c.grid_cell_factor, ">= 1");
  RequireConfig("OutlineConfig", c.grid_cell_m >= 0.0, "grid_cell_m", c.grid_cell_m, ">= 0");
  RequireConfig("OutlineConfig", c.threads >= 0, "threads", c.threads, ">= 0");
  RequireConfig("OutlineConfig", c.max_grid_cells >= 16, "max_grid_cells",
                static_cast<double>(c.max_grid_cells), ">= 16");
}

double NoiseTolerancePixels(double range_m, double cos_incidence, double footprint_m, const OutlineConfig& config) {
  const double q = config.footprint_pixels;
  if (!(range_m > 0.0) || !(footprint_m > 0.0) || !std::isfinite(range_m) || !std::isfinite(footprint_m) ||
      !std::isfinite(cos_incidence))
    return q;
  const double c = std::clamp(std::abs(cos_incidence), 1e-3, 1.0);
  const double s = std::sqrt(1.0 - c * c);
  const double alpha_r = footprint_m * std::sqrt(c);  // [m]: α·r
  const double noise_px = config.noise.Sigma(range_m) * s * c / alpha_r;
  return std::min(std::sqrt(q * q + noise_px * noise_px), std::max(config.max_simplify_pixels, q));
}

std::string ToString(OutlineStatus status) {
  switch (status) {
    case OutlineStatus::kOk: return "ok";
    case OutlineStatus::kNoPoints: return "no_points";
    case OutlineStatus::kTooFewPoints: return "too_few_points";
    case OutlineStatus::kCollinear: return "collinear";
    case OutlineStatus::kTooSmall: return "too_small";
    case OutlineStatus::kBadPlane: return "bad_plane";
  }
  return "unknown";
}

std::vector<Eigen::Vector3d> RingToWorld(const PlanarPolygon& p, const Ring2& ring) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(ring.size());
  for (const Eigen::Vector2d& uv : ring) out.push_back(p.frame.ToWorld(uv));
  return out;
}

std::vector<PlanarPolygon> OutlineResult::AllPolygons() const {
  std::vector<PlanarPolygon> all;
  for (const RegionOutline& r : regions) all.insert(all.end(), r.polygons.begin(), r.polygons.end());
  return all;
}

RegionStatistics ComputeRegionStatistics(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                                         const std::vector<Plane>& planes) {
  if (labels.size() != cloud.size())
    throw std::invalid_argument("ExtractOutlines: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(cloud.size()) + " points");
  const std::size_t k_max = planes.size();
  RegionStatistics stats;
  stats.point_count.assign(k_max + 1, 0);
  std::vector<double> sum2(k_max + 1, 0.0);
  std::vector<char> plane_ok(k_max + 1, 0);
  // The planes as (n, d) rows for the per-point pass; an unusable plane gets no distances.
  std::vector<std::array<double, 4>> coeff(k_max + 1, {0.0, 0.0, 0.0, 0.0});
  for (std::size_t k = 1; k <= k_max; ++k) {
    const Plane& p = planes[k - 1];
    plane_ok[k] = UsablePlane(p) ? 1 : 0;
    if (plane_ok[k]) coeff[k] = {p.normal.x(), p.normal.y(), p.normal.z(), p.d};
  }
  std::vector<std::size_t>& count = stats.point_count;
  bool all_usable = true;
  // One pass over the labels: counts, RMS plane distances, and whether any labelled point is
  // not usable (not finite, or on an unusable plane), which needs a masked copy of the labels.
  // Runs of one label are summed in registers (labels come in long runs along the rows).
  const std::uint32_t* lab = labels.data();
  const Eigen::Vector3f* pts = cloud.points.data();
  const std::size_t n = labels.size();
  for (std::size_t i = 0; i < n;) {
    const std::uint32_t l = lab[i];
    std::size_t end = i + 1;
    while (end < n && lab[end] == l) ++end;
    if (l == 0) {
      i = end;
      continue;
    }
    if (l > k_max)
      throw std::invalid_argument("ExtractOutlines: label " + std::to_string(l) + " of point " + std::to_string(i) +
                                  " exceeds the " + std::to_string(k_max) + " planes");
    const std::array<double, 4>& c = coeff[l];
    auto distance = [&c](const Eigen::Vector3f& pf) { return c[0] * pf.x() + c[1] * pf.y() + c[2] * pf.z() + c[3]; };
    // Fast path: no check per point; a NaN or infinite coordinate makes the run's sum non-finite
    // (floats squared stay finite in double), and then the run is summed again point by point.
    double s0 = 0.0, s1 = 0.0;
    std::size_t k = i;
    for (; k + 1 < end; k += 2) {  // two sums: independent additions
      const double a = distance(pts[k]), b = distance(pts[k + 1]);
      s0 += a * a;
      s1 += b * b;
    }
    if (k < end) {
      const double a = distance(pts[k]);
      s0 += a * a;
    }
    if (std::isfinite(s0 + s1)) {
      count[l] += end - i;
      sum2[l] += s0 + s1;
    } else {
      for (k = i; k < end; ++k) {
        const Eigen::Vector3f& pf = pts[k];
        if (!std::isfinite(pf.x() + pf.y() + pf.z())) {  // NaN or ±inf in any coordinate
          all_usable = false;
          continue;
        }
        ++count[l];
        const double e = distance(pf);
        sum2[l] += e * e;
      }
    }
    i = end;
  }
  for (std::size_t k = 1; k <= k_max; ++k) all_usable = all_usable && (plane_ok[k] || count[k] == 0);
  stats.all_usable = all_usable;
  stats.rms_plane_distance_m.assign(k_max + 1, 0.0);
  for (std::size_t k = 1; k <= k_max; ++k)
    if (plane_ok[k] && count[k] > 0) stats.rms_plane_distance_m[k] = std::sqrt(sum2[k] / static_cast<double>(count[k]));
  return stats;
}

OutlineResult ExtractOutlines(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                              const std::vector<Plane>& planes, const OutlineConfig& config) {
  Validate(config);
  return ExtractOutlines(cloud, labels, planes, ComputeRegionStatistics(cloud, labels, planes), config);
}

OutlineResult ExtractOutlines(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                              const std::vector<Plane>& planes, const RegionStatistics& stats,
                              const OutlineConfig& config) {
  Validate(config);
  if (labels.size() != cloud.size())
    throw std::invalid_argument("ExtractOutlines: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(cloud.size()) + " points");
  const std::size_t k_max = planes.size();
  if (stats.point_count.size() != k_max + 1 || stats.rms_plane_distance_m.size() != k_max + 1)
    throw std::invalid_argument("ExtractOutlines: statistics for " + std::to_string(stats.point_count.size()) +
                                " labels, " + std::to_string(k_max + 1) + " expected (planes + 1)");
  const std::vector<std::size_t>& count = stats.point_count;
  const bool all_usable = stats.all_usable;
  std::vector<char> plane_ok(k_max + 1, 0);
  for (std::size_t k = 1; k <= k_max; ++k) plane_ok[k] = UsablePlane(planes[k - 1]) ? 1 : 0;
  const std::uint32_t* lab = labels.data();
  const Eigen::Vector3f* pts = cloud.points.data();
  OutlineResult result;
  result.regions.resize(k_max);
  std::vector<std::uint32_t> masked;  // labels of valid points on usable planes, when they differ
  if (!all_usable) {
    masked.assign(labels.size(), 0);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const std::uint32_t l = lab[i];
      const Eigen::Vector3f& pf = pts[i];
      if (l != 0 && plane_ok[l] && std::isfinite(pf.x() + pf.y() + pf.z())) masked[i] = l;
    }
  }
  const std::vector<std::uint32_t>& usable = all_usable ? labels : masked;
  for (std::size_t k = 1; k <= k_max; ++k) {
    RegionOutline& region = result.regions[k - 1];
    region.plane_id = static_cast<std::uint32_t>(k);
    region.point_count = count[k];
    if (!plane_ok[k]) {
      region.status = OutlineStatus::kBadPlane;
      continue;
    }
    region.rms_plane_distance_m = stats.rms_plane_distance_m[k];
    if (count[k] == 0) region.status = OutlineStatus::kNoPoints;
    else if (count[k] < 3) region.status = OutlineStatus::kTooFewPoints;
  }
  const bool trace = config.method == OutlineMethod::kConcave && cloud.organized();
  OutlineRegions(cloud, usable, planes, count, config, trace, result.regions);
  return result;
}

}  // namespace facet::polygon
