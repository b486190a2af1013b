#pragma once
/// \file The field maps as pictures and tables: heat-map PNGs of a column map (x to the right,
/// y up, one pixel per voxel column) and one CSV row per mapped column.
#include <filesystem>
#include <string>
#include <vector>

#include "facet/io/label_image.hpp"
#include "facet/voxel/columns.hpp"

namespace facet::field {

/// Heat map of `values` (nx × ny, row r = column y0 + r): black where NaN, dark blue at 0 through
/// green and yellow to red at max_value (values above are red). max_value <= 0 takes the largest
/// finite value. Each map pixel is drawn as scale × scale image pixels (scale 1..16).
io::RgbImage HeatMap(const std::vector<float>& values, std::uint32_t nx, std::uint32_t ny, double max_value,
                     std::uint32_t scale = 4);

/// "x_m,y_m,ground_z_m,height_m,density,plant_voxels,volume_m3" for every column with data
/// (x_m, y_m: the column's centre).
std::string ColumnsCsv(const voxel::ColumnMaps& maps);

/// height.png, density.png and columns.csv in `dir`, written atomically; returns their paths.
std::vector<std::filesystem::path> WriteColumnMaps(const std::filesystem::path& dir,
                                                   const voxel::ColumnMaps& maps);

}  // namespace facet::field
