#pragma once
// Boundary rings of every label of a W×H label grid, in one pass over the grid.
//
// Both tracers walk the same marching-squares cells (2×2 blocks of pixel centres) with
// 4-connected regions (diagonal pixels are separate parts), each boundary step visited once:
// - TraceLabelContours: a vertex per step, halfway between a pixel F of the label and its
//   4-neighbour G of another label (or outside the grid): image position F + dir/2.
// - TraceCornerRings: the boundary of the union of the region's pixel squares, a vertex only at the
//   pixel corners where it turns (straight runs carry none). Where two diagonal pixels of the label
//   meet at a corner (a saddle), each ring's vertex is moved 1/64 px towards its own pixel's centre,
//   so no two rings or ring passes share a point.
// Rings keep F on their left (x = column, y = row, taken as a mathematical frame), so outer rings
// have positive and hole rings negative signed area; rings are simple and mutually disjoint.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace facet::polygon::detail {

struct ContourVertex {
  std::uint32_t pixel = 0;  ///< F, index v·W + u
  std::uint8_t dir = 0;     ///< 0: +u, 1: +v, 2: −u, 3: −v (G = F + dir)
  bool corner() const { return false; }  ///< vertices are edge midpoints only
};

struct ContourRing {
  std::uint32_t label = 0;
  std::vector<ContourVertex> vertices;
  double signed_area_px = 0.0;  ///< [px²] > 0 outer ring, < 0 hole
};

/// Every ring of every non-zero label. `labels` has width·height entries.
std::vector<ContourRing> TraceLabelContours(const std::vector<std::uint32_t>& labels, std::uint32_t width,
                                            std::uint32_t height);

/// A vertex of a corner ring: image position (x, y) / kCornerScale [px] (pixel centres at
/// integers) and the pixel of the label whose corner it is.
constexpr std::int32_t kCornerScale = 64;
struct CornerVertex {
  std::int32_t x = 0, y = 0;
  std::uint32_t pixel = 0;
  Eigen::Vector2d Image() const { return {x / double(kCornerScale), y / double(kCornerScale)}; }
};
struct CornerRing {
  std::uint32_t label = 0;
  std::uint32_t first = 0, count = 0;  ///< vertices[first, first + count) of CornerRings
  double signed_area_px = 0.0;         ///< [px²] > 0 outer ring, < 0 hole
};
/// Single-pixel rings (an isolated pixel of a label, or one pixel of another label whose 8
/// neighbours all carry the label) that are certainly below their area filters: recognised from
/// the pixel and its neighbours when the scan reaches them, and then never walked or stored.
/// Per label, the lift of image point x = (x, y, 1) onto the plane has Jacobian determinant
/// c / w(x)³ with w affine (PlaneLifter::MaxAreaPerPixel), so a pixel's square lifts to at most
/// c / w_min³ with w_min the smallest w over its corners (w signed so that in front of the sensor
/// is positive): below `min_area` when w_min > ∛(c / min_area).
struct SinglePixelDrop {
  struct Label {
    double ax = 0.0, ay = 0.0, az = 0.0;  ///< w(x) = ax·x + ay·y + az (in front: w > 0)
    double half = 0.0;                    ///< ½(|ax| + |ay|): w(centre) − half = w_min over a pixel
    double island_w = std::numeric_limits<double>::infinity();  ///< drop isolated pixels when w_min > this
    double hole_w = std::numeric_limits<double>::infinity();    ///< drop one-pixel holes when w_min > this
    /// Any walked ring of A px² whose box has w_min: dropped when w_min > 0 and w_min³ > k·A, with
    /// k = c / min_hole_area_m2 for holes and c / min(min_polygon_area_m2, min_hole_area_m2) for
    /// outer rings (so every hole inside a dropped outer ring, smaller and in its box, goes too).
    double outer_k = std::numeric_limits<double>::infinity(),
           hole_k = std::numeric_limits<double>::infinity();
  };
  std::vector<Label> labels;  ///< [label]; labels beyond its size are never dropped
  /// Whether the square of pixel (u, v) lifts to less than the island (or hole) area filter.
  bool Below(std::uint32_t label, int u, int v, bool hole) const {
    const Label& l = labels[label];
    return l.ax * u + l.ay * v + l.az - l.half > (hole ? l.hole_w : l.island_w);
  }
  /// Whether a walked ring of |area_px| px² within the image box [x0, x1]×[y0, y1] [px] certainly
  /// lifts to less than its filter.
  bool Below(std::uint32_t label, double area_px, double x0, double y0, double x1, double y1,
             bool hole) const {
    const Label& l = labels[label];
    // w_min over the box: w at its centre less half its extents along |∂w/∂x|, |∂w/∂y| (margins
    // for rounding as in `half`).
    const double w = l.ax * 0.5 * (x0 + x1) + l.ay * 0.5 * (y0 + y1) + l.az -
                     0.5 * (std::abs(l.ax) * (x1 - x0) + std::abs(l.ay) * (y1 - y0)) * (1.0 + 1e-9) -
                     1e-12 * std::abs(l.az);
    return w > 0.0 && w * w * w > (hole ? l.hole_k : l.outer_k) * area_px;
  }
};
/// A corner box (x0, y0, x1, y1) [1/kCornerScale px] holding nothing (x0 > x1): the start of a
/// min / max accumulation.
inline constexpr std::array<std::int32_t, 4> kEmptyCornerBox{
    std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::max(),
    std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::min()};
struct CornerRings {
  std::vector<CornerVertex> vertices;  ///< every ring's vertices, ring after ring
  std::vector<CornerRing> rings;
  /// Per label (when a SinglePixelDrop was given): how many rings were dropped, and the bounding
  /// box (x0, y0, x1, y1) [1/kCornerScale px] of the dropped islands' corners (kEmptyCornerBox: none).
  std::vector<std::uint32_t> dropped;
  std::vector<std::array<std::int32_t, 4>> dropped_island_box;
};
/// Every ring of every non-zero label as pixel-corner rings. `labels` has width·height entries.
/// `bands` > 1: the rows are split into that many bands traced as parallel tasks (in the current
/// task arena), each ring by the band where the serial scan starts it; the output is the serial
/// one (bands = 1), the same rings in the same order with the same vertices.
CornerRings TraceCornerRings(const std::vector<std::uint32_t>& labels, std::uint32_t width,
                             std::uint32_t height, const SinglePixelDrop* drop = nullptr,
                             std::size_t bands = 1);

/// Image position of a vertex (pixel centres at integer coordinates).
Eigen::Vector2d ImagePosition(const ContourVertex& v, std::uint32_t width);
/// The neighbour G of a vertex as (u, v); may lie outside the grid.
Eigen::Vector2i OtherPixel(const ContourVertex& v, std::uint32_t width);

/// Drops vertices whose neighbours on the ring are collinear with them (exact: image positions
/// are half-integers). Keeps the ring's geometry, hence its validity.
std::vector<ContourVertex> RemoveCollinearVertices(const std::vector<ContourVertex>& ring, std::uint32_t width);

}  // namespace facet::polygon::detail
