#pragma once
// The buffers of the cell-level grower (cell_growing.hpp), kept by CellGrowWorkspace across frames.
#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "facet/core/plane.hpp"
#include "facet/core/plane_accumulator.hpp"
#include "facet/segmentation/cell_growing.hpp"
#include "finalize.hpp"
#include "merge.hpp"
#include "region_grower.hpp"

namespace facet::detail {

/// Raw float sums of one cell from the raster pass, about `ref` (its first valid pixel).
struct RasterSums {
  Eigen::Vector3f ref = Eigen::Vector3f::Zero();
  float n = 0.0f;
  float sx = 0.0f, sy = 0.0f, sz = 0.0f;
  float sxx = 0.0f, sxy = 0.0f, sxz = 0.0f, syy = 0.0f, syz = 0.0f, szz = 0.0f;
  std::uint32_t inner_pairs = 0;  ///< valid neighbouring pixel pairs inside the cell (left, up)
  std::uint32_t jumps = 0;        ///< ... of them farther apart than δ
  std::uint16_t left_pairs = 0;   ///< valid pixel pairs across the cell's left border
  std::uint16_t left_near = 0;    ///< ... of them closer than δ
  std::uint16_t top_pairs = 0;    ///< same across the upper border
  std::uint16_t top_near = 0;
};

/// A planar cell's statistics in double.
struct PlanarCell {
  PlaneAccumulator moments;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< moments.Covariance()
  double mse = 0.0;  ///< λ1 of the covariance (Fit's mse); the plane is fitted when the cell seeds a region
  double gamma = 0.0;     ///< γ at the cell's centroid [m]
  double sigma_sq = 0.0;  ///< σ²(r) at the centroid (noise-aware ε) [m²]
  bool clean = false;     ///< no pixel pair inside the cell farther apart than δ
};

/// One region of the cell graph.
struct CellRegion {
  PlaneAccumulator moments;  ///< the region's cells
  Plane plane;               ///< refitted after growing by refit_fraction
  std::uint64_t fitted_count = 0;
  double sigma_sq_sum = 0.0;  ///< Σ n·σ² over its cells
};

struct CellEntry {
  float dist_sq;
  std::uint32_t cell;
  bool operator<(const CellEntry& o) const { return dist_sq > o.dist_sq; }  // nearest on top
};

}  // namespace facet::detail

namespace facet {

struct CellGrowWorkspace::Buffers {
  std::vector<detail::RasterSums> sums;
  std::vector<detail::RasterSums> coarse_sums;  ///< the sums of the doubled side (cell_size.hpp)
  std::vector<detail::PlanarCell> planar;   ///< index: cell (only planar cells are filled)
  std::vector<std::uint8_t> is_planar;      ///< per cell
  std::vector<std::uint32_t> cell_region;   ///< per cell: region id (1-based) or 0
  std::vector<std::uint8_t> seed_tried;     ///< per cell
  std::vector<std::uint64_t> flat_order;    ///< planar cells: float mse bits << 32 | cell, ascending
  std::vector<std::uint64_t> flat_scratch;  ///< the radix sort's second buffer
  std::vector<detail::CellEntry> heap;
  std::vector<std::uint32_t> region_cells;
  std::vector<detail::CellRegion> regions;
  std::vector<std::uint64_t> pairs;              ///< merge candidates (a << 32 | b)
  std::vector<PlaneAccumulator> region_moments;  ///< the regions' moments for Merge / Finalize
  std::vector<std::uint32_t> tentative;          ///< per pixel: nearest plane within γ, or 0
  std::vector<std::uint32_t> stack;
  std::vector<std::uint8_t> cell_mode;    ///< per cell: see CellMode in cell_pixels.cpp
  std::vector<std::uint32_t> flooded;     ///< pixels of cells next to no region labelled by the flood
  std::vector<std::uint32_t> candidates;  ///< pixels with a tentative region of another cell (step 5)
  std::vector<std::uint32_t> zone;        ///< per cell: nearest region (merge candidates)
  std::vector<std::uint32_t> zone_stamp;  ///< per region: the last region whose candidates took it
  std::vector<std::uint32_t> zone_list;   ///< one region's candidate partners
  std::vector<Plane> planes;              ///< region k's plane at index k (0 unused)
  detail::MergeScratch merge;
  detail::GrowerBuffers leftover_grower;     ///< the pixel grower of step 6
  std::vector<std::uint8_t> leftover_tried;  ///< per pixel (step 6)
  std::vector<std::uint8_t> leftover_reach;     ///< per pixel: its free δ-component small / large (step 6)
  std::vector<std::uint32_t> leftover_visited;  ///< one flood's pixels (step 6)
  std::vector<std::uint32_t> label_regions;  ///< per label id after step 6: its region after the leftover merge
  detail::FinalizeScratch finalize;
};

}  // namespace facet
