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
#include <cstdint>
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
struct CornerRings {
  std::vector<CornerVertex> vertices;  ///< every ring's vertices, ring after ring
  std::vector<CornerRing> rings;
};
/// Every ring of every non-zero label as pixel-corner rings. `labels` has width·height entries.
CornerRings TraceCornerRings(const std::vector<std::uint32_t>& labels, std::uint32_t width, std::uint32_t height);

/// Image position of a vertex (pixel centres at integer coordinates).
Eigen::Vector2d ImagePosition(const ContourVertex& v, std::uint32_t width);
/// The neighbour G of a vertex as (u, v); may lie outside the grid.
Eigen::Vector2i OtherPixel(const ContourVertex& v, std::uint32_t width);

/// Drops vertices whose neighbours on the ring are collinear with them (exact: image positions
/// are half-integers). Keeps the ring's geometry, hence its validity.
std::vector<ContourVertex> RemoveCollinearVertices(const std::vector<ContourVertex>& ring, std::uint32_t width);

}  // namespace facet::polygon::detail
