#pragma once
/// \file The cell-level organized grower: seed 000's region growing run over s×s pixel cells
/// instead of pixels (after CAPE, Proença & Gao 2018), the fast path of GrowRegionsOrganized
/// (GrowConfig::grow_cells).
///
/// 1. One raster pass over the image sums float moments per cell (about the cell's first valid
///    pixel; branch-free loops over structure-of-arrays rows that the compiler vectorises at the
///    baseline ISA) and tests δ between each pixel and its left and upper neighbour: a pair
///    inside a cell farther apart than δ is a depth discontinuity, pairs across a cell border
///    count towards that border's δ-connectivity. At AutoCellSize's side s, the sums of the cells of
///    2s are then added up from those of s where the frame allows the larger side (see AutoCellSize).
/// 2. A cell is planar when at least half its pixels are valid, at most 1/8 of its inner pixel
///    pairs are δ apart (more: a depth discontinuity), its points define a plane (not collinear)
///    and its plane MSE is below ε (noise-aware: ε from σ at the cell's centroid range).
/// 3. Regions grow over the 4-connected cell graph from the flattest free planar cell, a priority
///    queue of cells nearest (centroid distance) first. A neighbouring planar cell joins when seed
///    000's three tests hold on the cells: δ (at least half of the pixel pairs across the shared
///    border, and at least one, are closer than δ), γ (the RMS distance of the cell's pixels to the
///    region's plane, from the moments, is below γ) and ε (MSE of the merged moments below ε; an
///    upper bound from the current plane first, the eigen solve only when it does not decide).
///    The plane is refitted after the region grew by refit_fraction.
/// 4. Coplanar regions merge (the same rule as the pixel grower, on the cells' moments; candidate
///    pairs from the cell graph: regions whose zones, the cells nearest to each region, touch, and
///    pairs with a common such neighbour), then a border cell moves to a
///    neighbouring region whose plane is at most half as far (RMS) as its own and within γ
///    (refine_boundaries).
/// 5. Per-pixel labels: the valid pixels of a clean planar cell (no δ jump inside) whose 8
///    neighbouring cells are all of its region take its label without a test. Every other pixel of a cell that is, or touches, a
///    region is tested against the planes of the regions of its cell and the 8 neighbouring
///    cells: it takes the nearest plane within γ, if it is δ-connected (8-neighbourhood) to a pixel
///    of that region (a flood from the labelled pixels, which also enters cells next to no region).
/// 6. More than θ valid pixels still unlabelled: the pixel grower grows over them (surfaces too
///    thin to hold a planar cell). Each of its regions is then offered to step 4's coplanar merge
///    with every region before it whose plane the smaller part's pixels lie within γ of (RMS): a
///    part of a surface the cells missed, as the floor between a table's legs, joins that surface.
/// 7. Regions of at most θ pixels are dissolved (Finalize, as in the pixel grower).
///
/// Not done on this path: the pixel grower's nearest-plane refinement of single points, the
/// thin-strip pass, shared intersection points, seed order (always flattest cell first, then raster
/// order: deterministic, config.seed unused).
#include <cstdint>
#include <memory>

#include "facet/core/point_cloud.hpp"
#include "facet/segmentation/region_growing.hpp"
#include "facet/segmentation/segmentation_result.hpp"

namespace facet {

/// The geometric cell side [px] of the cell grower, where GrowConfig::grow_cell_size_px = 0 starts:
/// the largest of 8, 4, 2 with at least 32 cells along the image's shorter side and s² <= θ (a
/// plane of about θ pixels then still holds whole cells). 640×480 → 8; 176×144, 204×204,
/// 361×181 → 4. The grower then takes 2s instead when 2s <= 8, (2s)² <= θ, the shorter side holds
/// at least 16 cells of 2s, and the frame's δ jumps spoil cells as curves do, not as scattered
/// pixels: with c(s) the share of s cells without a δ jump, c(2s) >= c(s)³ (outliers give
/// c(2s) = c(s)⁴, object edges ≈ c(s)²; both shares from the raster pass at s). So 176×144,
/// 204×204 and 361×181 frames take 8 px unless outliers or speckle are spread over their surfaces.
std::uint32_t AutoCellSize(std::uint32_t width, std::uint32_t height, std::size_t theta);

/// The buffers of the cell grower. Keep one (and the SegmentationResult) across frames of the
/// same size: then a frame allocates nothing.
class CellGrowWorkspace {
 public:
  CellGrowWorkspace();
  ~CellGrowWorkspace();
  CellGrowWorkspace(CellGrowWorkspace&&) noexcept;
  CellGrowWorkspace& operator=(CellGrowWorkspace&&) noexcept;
  struct Buffers;
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

/// Cell-level growing of an organized cloud (see the file comment). Uses config.thresholds,
/// merge_coplanar and grow_cell_size_px; throws std::invalid_argument for a bad config or an
/// unorganized cloud. `result`'s label buffer is reused.
void GrowRegionsCells(const PointCloud& cloud, const GrowConfig& config, CellGrowWorkspace& workspace,
                      SegmentationResult& result);
SegmentationResult GrowRegionsCells(const PointCloud& cloud, const GrowConfig& config, CellGrowWorkspace& workspace);

}  // namespace facet
