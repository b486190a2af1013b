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
#include "detail/lift_rings.hpp"
#include "detail/outline_internal.hpp"
#include "detail/parallel.hpp"
#include "detail/plane_lifter.hpp"
#include "facet/polygon/simplify.hpp"

namespace facet::polygon::detail {
namespace {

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
  // Indices wrap by comparison, not `%` (an integer division per use: tens of cycles each).
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t a = idx[j], b = j + 1 == m ? idx[0] + n : idx[j + 1];
    // One pass of sums, relative to the first vertex (no cancellation at large coordinates): the
    // vertices a..b in order, in two runs when the edge wraps past vertex n − 1.
    const Eigen::Vector2d o = full[a];
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
    const auto add = [&](std::size_t from, std::size_t to) {  // vertices [from, to)
      for (std::size_t k = from; k < to; ++k) {
        const Eigen::Vector2d d = full[k] - o;
        sx += d.x();
        sy += d.y();
        sxx += d.x() * d.x();
        sxy += d.x() * d.y();
        syy += d.y() * d.y();
      }
    };
    add(a, std::min(b + 1, n));
    if (b >= n) add(0, b + 1 - n);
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
    const std::size_t i = j == 0 ? m - 1 : j - 1;  // line i ends at vertex j, line j starts there
    const Eigen::Vector2d& kept = full[idx[j]];
    out[j] = kept;
    const double det = dir[i].x() * dir[j].y() - dir[i].y() * dir[j].x();
    if (std::abs(det) < 0.1) continue;  // nearly parallel: keep the vertex
    const Eigen::Vector2d w = centre[j] - centre[i];
    const double t = (w.x() * dir[j].y() - w.y() * dir[j].x()) / det;
    const Eigen::Vector2d x = centre[i] + t * dir[i];
    const double reach = 0.25 * std::min((full[idx[i]] - kept).norm(), (full[idx[j + 1 == m ? 0 : j + 1]] - kept).norm());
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
  // Each edge's length and direction once per step (the values norm() and normalized() give: the
  // same square root, the same division), not three square roots and two divisions per vertex.
  std::vector<Eigen::Vector2d> unit;  // flat over the rings: edge i runs from vertex i to i + 1
  unit.reserve(VertexCount(p));
  for (int step = 0; step < 2; ++step) {
    double perimeter = 0.0;
    unit.clear();
    rings([&](Ring2& r) {
      const std::size_t n = r.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d e = r[i + 1 == n ? 0 : i + 1] - r[i];
        const double z = e.squaredNorm(), length = std::sqrt(z);
        perimeter += length;
        unit.push_back(z > 0.0 ? Eigen::Vector2d(e / length) : e);
      }
    });
    if (!(perimeter > 0.0)) break;
    const double delta = (area - Area(p)) / perimeter;
    std::size_t base = 0;
    rings([&](Ring2& r) {
      const std::size_t n = r.size();
      Ring2 moved(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& d1 = unit[base + (i == 0 ? n - 1 : i - 1)];
        const Eigen::Vector2d& d2 = unit[base + i];
        const Eigen::Vector2d r1(d1.y(), -d1.x()), r2(d2.y(), -d2.x());
        const double c = 1.0 + r1.dot(r2);
        moved[i] = c > 0.1 ? Eigen::Vector2d(r[i] + delta * (r1 + r2) / c) : r[i];
      }
      r = std::move(moved);
      base += n;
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

// One part's simplification: its inputs, then its result (written by the task that runs it).
struct PartJob {
  const Part* part = nullptr;
  double area = 0.0;  // [m²] traced area, holes subtracted
  Polygon2 polygon;
  double used = 0.0;  // τ used [px]
  bool ok = false;
};

// The polygons of one region; false when its rings do not lift to valid polygons. The parts are
// simplified as independent tasks (`par`) and gathered in the serial order.
bool BuildRegion(const CornerRings& traced, const std::vector<std::uint32_t>& ring_ids, const RayField& rays,
                 const Plane& plane, const PlaneFrame& frame, const OutlineConfig& config,
                 const Parallel& par, std::vector<Eigen::Vector2d>& image,
                 std::vector<Eigen::Vector2d>& lifted, RegionOutline& region) {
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
  const bool any = !parts.empty();
  std::vector<PartJob> jobs;
  for (const Part& part : parts) {
    if (rr.skipped[part.outer]) continue;
    double area = rr.plane_area[part.outer];
    for (const std::size_t h : part.holes) area -= rr.plane_area[h];
    if (area < config.min_polygon_area_m2) continue;
    jobs.push_back({&part, area, {}, 0.0, false});
  }
  ForEachIndex(par, jobs.size(), [&](std::size_t j) {
    PartJob& job = jobs[j];
    const double tolerance =
        config.noise_tolerance
            ? PartTolerance(rr, *job.part, traced.rings[ring_ids[job.part->outer]].signed_area_px, plane,
                            frame, rays.origin(), config)
            : config.simplify_pixels;
    job.ok = SimplifyPart(rr, *job.part, job.area, tolerance, config, job.polygon, job.used);
  });
  // Each polygon with its area: the sort below compares areas, computed once each (the same
  // comparisons as through Area, so the same order).
  std::vector<std::pair<double, Polygon2>> polygons;
  polygons.reserve(jobs.size());
  for (PartJob& job : jobs) {
    if (!job.ok) return false;
    region.tolerance = std::max(region.tolerance, job.used);
    const double kept_area = Area(job.polygon);
    polygons.emplace_back(kept_area, std::move(job.polygon));
  }
  std::sort(polygons.begin(), polygons.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (auto& entry : polygons)
    region.polygons.push_back({region.plane_id, plane, frame, std::move(entry.second)});
  if (any && region.polygons.empty()) region.status = OutlineStatus::kTooSmall;
  return true;
}

}  // namespace

void OutlineOrganized(const PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                      const std::vector<Plane>& planes, const OutlineConfig& config, const Parallel& par,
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
  const CornerRings traced =
      TraceCornerRings(labels, cloud.width, cloud.height, &drop, TraceBands(par, cloud.height));
  std::vector<std::vector<std::uint32_t>> by_label(planes.size() + 1);
  for (std::uint32_t r = 0; r < traced.rings.size(); ++r) {
    if (traced.rings[r].label > planes.size())  // statistics given for other labels
      throw std::invalid_argument("ExtractOutlines: label " + std::to_string(traced.rings[r].label) +
                                  " exceeds the " + std::to_string(planes.size()) + " planes");
    by_label[traced.rings[r].label].push_back(r);
  }
  // Every ring belongs to one region and is lifted into its own slots of these frame-wide arrays,
  // so the regions' tasks write disjoint elements; each writes only its own RegionOutline.
  std::vector<Eigen::Vector2d> image(traced.vertices.size()), lifted(traced.vertices.size());
  std::vector<std::size_t> busy;  // labels with rings to outline
  for (std::size_t k = 1; k <= planes.size(); ++k) {
    RegionOutline& region = regions[k - 1];
    if (region.status != OutlineStatus::kOk) continue;
    if (by_label[k].empty()) {  // every ring (if any) dropped while tracing: all below the area filter
      if (traced.dropped[k] > 0) region.status = OutlineStatus::kTooSmall;
      continue;
    }
    busy.push_back(k);
  }
  ForEachIndex(par, busy.size(), [&](std::size_t b) {
    const std::size_t k = busy[b];
    RegionOutline& region = regions[k - 1];
    const Plane& plane = planes[k - 1];
    const PlaneFrame frame = PlaneFrame::Of(plane);
    if (!BuildRegion(traced, by_label[k], rays, plane, frame, config, par, image, lifted, region)) {
      region.polygons.clear();
      region.tolerance = 0.0;
      region.status = OutlineStatus::kOk;
      region.used_grid_fallback = true;
    }
  });
}

}  // namespace facet::polygon::detail
