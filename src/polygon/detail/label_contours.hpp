#pragma once
// Boundary rings of every label of a W×H label grid by marching squares over pixel centres.
//
// A vertex sits halfway between a pixel F of the label and its 4-neighbour G of another label (or
// outside the grid): image position F + dir/2 with dir the unit step from F to G. Rings keep F on
// their left (x = column, y = row, taken as a mathematical frame), so outer rings have positive
// and hole rings negative signed area; regions are 4-connected (diagonal pixels are separate
// parts). Rings are simple and no two rings share a vertex, because each (F, dir) pair is the
// vertex of exactly one ring.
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

/// Image position of a vertex (pixel centres at integer coordinates).
Eigen::Vector2d ImagePosition(const ContourVertex& v, std::uint32_t width);
/// The neighbour G of a vertex as (u, v); may lie outside the grid.
Eigen::Vector2i OtherPixel(const ContourVertex& v, std::uint32_t width);

/// Drops vertices whose neighbours on the ring are collinear with them (exact: image positions
/// are half-integers). Keeps the ring's geometry, hence its validity.
std::vector<ContourVertex> RemoveCollinearVertices(const std::vector<ContourVertex>& ring, std::uint32_t width);

}  // namespace facet::polygon::detail
