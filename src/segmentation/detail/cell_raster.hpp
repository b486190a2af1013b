#pragma once
// Step 1 of the cell-level grower (cell_growing.hpp): float moments per cell and the δ tests
// between neighbouring pixels, in one pass over the range image written for the vectoriser.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cell_layout.hpp"
#include "cell_workspace.hpp"
#include "facet/core/point_cloud.hpp"

namespace facet::detail {

/// Fills b.sums (one RasterSums per cell: moments about the cell's first valid pixel in raster
/// order, the δ tests between each valid pixel and its left and upper valid neighbour) and
/// `labels` (0 valid, kInvalidLabel invalid); returns the number of valid pixels. One strip of a
/// cell row (size image rows by at most 128 pixels, whole cells) at a time: each image row is
/// split into x, y, z and weight arrays (invalid pixels become zeros of weight 0), one branch-free
/// loop adds every pixel's terms into sums per pixel column, which are reduced per cell at the
/// end of the strip. Allocates nothing once b.sums has the grid's size (the scratch is on the stack).
/// `isa`: kAuto runs the per-pixel loop with AVX where the CPU has it (x86-64), kBaseline always
/// at the baseline ISA (SSE2); both give the same bits (each column sum is one lane's IEEE chain).
enum class RasterIsa { kAuto, kBaseline };
std::size_t SumCells(const PointCloud& cloud, const CellLayout& layout, float delta_sq,
                     CellGrowWorkspace::Buffers& b, std::vector<std::uint32_t>& labels,
                     RasterIsa isa = RasterIsa::kAuto);

}  // namespace facet::detail
