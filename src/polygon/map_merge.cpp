// MergeMapPolygons (map_merge.hpp): coplanar polygons of a map's frames, grouped and united on a
// raster in the group's plane.
#include "facet/polygon/map_merge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "detail/outline_internal.hpp"
#include "facet/core/validate.hpp"

namespace facet::polygon {
namespace {

// A polygon moved into the world frame: its rings in the seed 000 frame of the moved plane.
struct WorldPolygon {
  Plane plane;
  PlaneFrame frame;
  Polygon2 polygon;
  double area = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector2d lo, hi;  // bounding box in `frame`
};

Ring2 MoveRing(const Ring2& ring, const PlaneFrame& from, const Pose3& T, const PlaneFrame& to) {
  Ring2 out;
  out.reserve(ring.size());
  for (const Eigen::Vector2d& uv : ring) out.push_back(to.ToPlane(T * from.ToWorld(uv)));
  return out;
}

bool FiniteRing(const Ring2& ring) {
  return std::all_of(ring.begin(), ring.end(), [](const Eigen::Vector2d& p) { return p.allFinite(); });
}

// The area centroid of a ring (its vertex mean when the area vanishes).
Eigen::Vector2d RingCentroid(const Ring2& ring) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero(), mean = Eigen::Vector2d::Zero();
  double twice = 0.0;
  const Eigen::Vector2d o = ring[0];
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector2d a = ring[i] - o, b = ring[(i + 1) % ring.size()] - o;
    const double c = a.x() * b.y() - a.y() * b.x();
    twice += c;
    sum += (a + b) * c;
    mean += ring[i];
  }
  if (std::abs(twice) < 1e-300) return mean / static_cast<double>(ring.size());
  return o + sum / (3.0 * twice);
}

std::vector<WorldPolygon> MoveToWorld(const std::vector<FramePolygons>& frames) {
  std::vector<WorldPolygon> out;
  for (const FramePolygons& f : frames) {
    const Eigen::Matrix3d R = f.T_world_frame.rotation.toRotationMatrix();
    for (const PlanarPolygon& p : f.polygons) {
      if (p.polygon.outer.size() < 3 || !FiniteRing(p.polygon.outer)) continue;
      WorldPolygon w;
      w.plane.normal = (R * p.plane.normal).normalized();
      w.plane.d = p.plane.d - w.plane.normal.dot(f.T_world_frame.translation);
      if (!w.plane.normal.allFinite() || !std::isfinite(w.plane.d)) continue;
      w.frame = PlaneFrame::Of(w.plane);
      w.polygon.outer = MoveRing(p.polygon.outer, p.frame, f.T_world_frame, w.frame);
      for (const Ring2& h : p.polygon.holes)
        if (h.size() >= 3 && FiniteRing(h)) w.polygon.holes.push_back(MoveRing(h, p.frame, f.T_world_frame, w.frame));
      w.area = Area(w.polygon);
      if (!(w.area > 0.0) || !std::isfinite(w.area)) continue;
      w.centroid = w.frame.ToWorld(RingCentroid(w.polygon.outer));
      w.lo = w.hi = w.polygon.outer[0];
      for (const Eigen::Vector2d& q : w.polygon.outer) {
        w.lo = w.lo.cwiseMin(q);
        w.hi = w.hi.cwiseMax(q);
      }
      out.push_back(std::move(w));
    }
  }
  return out;
}

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The outer rings of a and b (b's in a's frame) overlap or come within `gap` of each other.
bool OutlinesMeet(const WorldPolygon& a, const WorldPolygon& b, double gap) {
  Ring2 bb;
  bb.reserve(b.polygon.outer.size());
  for (const Eigen::Vector2d& q : b.polygon.outer) bb.push_back(a.frame.ToPlane(b.frame.ToWorld(q)));
  Eigen::Vector2d lo = bb[0], hi = bb[0];
  for (const Eigen::Vector2d& q : bb) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  if ((lo.array() > a.hi.array() + gap).any() || (hi.array() < a.lo.array() - gap).any()) return false;
  const Ring2& ar = a.polygon.outer;
  if (PointInRing(ar, bb[0]) || PointInRing(bb, ar[0])) return true;
  for (std::size_t i = 0; i < ar.size(); ++i)
    for (std::size_t j = 0; j < bb.size(); ++j) {
      const Eigen::Vector2d &p = ar[i], &q = ar[(i + 1) % ar.size()], &r = bb[j], &s = bb[(j + 1) % bb.size()];
      if (SegmentsIntersect(p, q, r, s)) return true;
      if (std::min({PointSegmentDistance(p, r, s), PointSegmentDistance(r, p, q)}) <= gap) return true;
    }
  return false;
}

std::size_t Find(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Marks the cells of `g` whose centres are inside `polygon` (even-odd over all its rings).
void FillPolygon(const Polygon2& polygon, const detail::GridShape& g, std::vector<std::uint32_t>& grid,
                 std::vector<double>& xs) {
  double y_lo = polygon.outer[0].y(), y_hi = y_lo;
  for (const Eigen::Vector2d& p : polygon.outer) {
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
  }
  const auto row = [&](double y) { return (y - g.min.y()) / g.cell - 0.5; };
  const auto v0 = static_cast<std::int64_t>(std::max(0.0, std::ceil(row(y_lo))));
  const auto v1 = static_cast<std::int64_t>(std::min(static_cast<double>(g.height) - 1.0, std::floor(row(y_hi))));
  for (std::int64_t v = v0; v <= v1; ++v) {
    const double y = g.min.y() + (static_cast<double>(v) + 0.5) * g.cell;
    xs.clear();
    auto crossings = [&](const Ring2& ring) {
      for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const Eigen::Vector2d &a = ring[i], &b = ring[j];
        if ((a.y() > y) != (b.y() > y)) xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
      }
    };
    crossings(polygon.outer);
    for (const Ring2& h : polygon.holes) crossings(h);
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cells u with centre x in [xs[k], xs[k+1]).
      const double u_lo = std::ceil((xs[k] - g.min.x()) / g.cell - 0.5);
      const double u_hi = std::ceil((xs[k + 1] - g.min.x()) / g.cell - 0.5) - 1.0;
      const auto a = static_cast<std::int64_t>(std::max(0.0, u_lo));
      const auto b = static_cast<std::int64_t>(std::min(static_cast<double>(g.width) - 1.0, u_hi));
      for (std::int64_t u = a; u <= b; ++u) grid[static_cast<std::size_t>(v) * g.width + static_cast<std::size_t>(u)] = 1;
    }
  }
}

}  // namespace

void Validate(const MapMergeConfig& c) {
  RequireConfig("MapMergeConfig", c.max_angle_deg > 0.0 && c.max_angle_deg < 90.0, "max_angle_deg", c.max_angle_deg,
                "in (0, 90)");
  RequireConfig("MapMergeConfig", c.max_offset_m > 0.0, "max_offset_m", c.max_offset_m, "> 0");
  RequireConfig("MapMergeConfig", c.cell_m > 0.0 && std::isfinite(c.cell_m), "cell_m", c.cell_m, "> 0");
  RequireConfig("MapMergeConfig", c.simplify_m >= 0.0, "simplify_m", c.simplify_m, ">= 0");
  RequireConfig("MapMergeConfig", c.min_polygon_area_m2 >= 0.0, "min_polygon_area_m2", c.min_polygon_area_m2, ">= 0");
  RequireConfig("MapMergeConfig", c.min_hole_area_m2 >= 0.0, "min_hole_area_m2", c.min_hole_area_m2, ">= 0");
  RequireConfig("MapMergeConfig", c.max_grid_cells >= 16, "max_grid_cells", static_cast<double>(c.max_grid_cells),
                ">= 16");
}

std::string ToString(MapMergeStatus status) {
  switch (status) {
    case MapMergeStatus::kOk: return "ok";
    case MapMergeStatus::kNoPolygons: return "no_polygons";
    case MapMergeStatus::kTooSmall: return "too_small";
  }
  return "unknown";
}

MapMergeResult MergeMapPolygons(const std::vector<FramePolygons>& frames, const MapMergeConfig& config) {
  Validate(config);
  MapMergeResult result;
  const std::vector<WorldPolygon> polys = MoveToWorld(frames);
  result.input_polygons = polys.size();
  if (polys.empty()) {
    result.status = MapMergeStatus::kNoPolygons;
    return result;
  }
  // Groups: union of every coplanar pair whose outlines meet.
  const double cos_max = std::cos(config.max_angle_deg * std::numbers::pi / 180.0);
  std::vector<std::size_t> parent(polys.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < polys.size(); ++i)
    for (std::size_t j = i + 1; j < polys.size(); ++j) {
      const WorldPolygon &a = polys[i], &b = polys[j];
      if (a.plane.normal.dot(b.plane.normal) < cos_max) continue;
      if (std::abs(a.plane.SignedDistance(b.centroid)) > config.max_offset_m ||
          std::abs(b.plane.SignedDistance(a.centroid)) > config.max_offset_m)
        continue;
      if (Find(parent, i) == Find(parent, j) || !OutlinesMeet(a, b, config.cell_m)) continue;
      parent[Find(parent, i)] = Find(parent, j);
    }
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> group_of(polys.size(), polys.size());
  for (std::size_t i = 0; i < polys.size(); ++i) {
    const std::size_t root = Find(parent, i);
    if (group_of[root] == polys.size()) {
      group_of[root] = groups.size();
      groups.emplace_back();
    }
    groups[group_of[root]].push_back(i);
  }
  result.groups = groups.size();
  OutlineConfig finish;  // area filters and the Douglas–Peucker tolerance of FinishPolygons
  finish.simplify_pixels = 0.0;
  finish.simplify_sigmas = 0.0;
  finish.min_tolerance_m = config.simplify_m;
  finish.min_polygon_area_m2 = config.min_polygon_area_m2;
  finish.min_hole_area_m2 = config.min_hole_area_m2;
  std::vector<double> xs;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const std::vector<std::size_t>& members = groups[gi];
    if (members.size() > 1) ++result.merged_groups;
    // The group's plane: area-weighted normal through the area-weighted centroid.
    Eigen::Vector3d n = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (const std::size_t m : members) {
      n += polys[m].area * polys[m].plane.normal;
      c += polys[m].area * polys[m].centroid;
      total += polys[m].area;
    }
    const Plane plane = Plane::FromPointNormal(c / total, n);
    const PlaneFrame frame = PlaneFrame::Of(plane);
    std::vector<Polygon2> projected;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const std::size_t m : members) {
      Polygon2 p;
      p.outer = MoveRing(polys[m].polygon.outer, polys[m].frame, Pose3(), frame);
      for (const Ring2& h : polys[m].polygon.holes) p.holes.push_back(MoveRing(h, polys[m].frame, Pose3(), frame));
      for (const Eigen::Vector2d& q : p.outer) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      projected.push_back(std::move(p));
    }
    detail::GridShape g;
    if (!detail::FitGrid(lo, hi, config.cell_m, config.max_grid_cells, g)) continue;
    result.cell_m = std::max(result.cell_m, g.cell);
    std::vector<std::uint32_t> grid(static_cast<std::size_t>(g.width) * g.height, 0);
    for (const Polygon2& p : projected) FillPolygon(p, g, grid, xs);
    const detail::FinishedPolygons done =
        detail::FinishPolygons(detail::TraceOccupancy(grid, g.width, g.height, g.min, g.cell), 0.0, finish);
    for (const Polygon2& p : done.polygons)
      result.polygons.push_back({static_cast<std::uint32_t>(gi + 1), plane, frame, p});
  }
  if (result.polygons.empty()) result.status = MapMergeStatus::kTooSmall;
  return result;
}

}  // namespace facet::polygon
