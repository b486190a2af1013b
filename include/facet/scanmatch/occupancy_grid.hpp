#pragma once
/// \file Occupancy grid map from aligned scans (log-odds, rays traced from the laser origin to
/// each return), written in the ROS map_server convention: MAP.pgm (P5, 8 bit; 0 occupied,
/// 254 free, 205 unknown; first row = largest y), MAP.yaml beside it (image, resolution, origin
/// of the lower-left pixel, negate, occupied_thresh, free_thresh) and MAP.png (same pixels).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "facet/scanmatch/likelihood_field.hpp"

namespace facet::scanmatch {

struct OccupancyGridConfig {
  double resolution_m = 0.05;          ///< [m], (0, 10]
  double hit_log_odds = 0.85;          ///< [-], > 0, added at a return's cell
  double miss_log_odds = -0.4;         ///< [-], < 0, added along the ray before it
  double occupied_thresh = 0.65;       ///< [-], (free_thresh, 1), probability above: occupied
  double free_thresh = 0.196;          ///< [-], (0, occupied_thresh), probability below: free
  std::size_t max_cells = std::size_t{1} << 26;  ///< [-], > 0, larger maps are refused (status)
};

/// Throws std::invalid_argument naming the field and value.
void Validate(const OccupancyGridConfig& config);

enum class GridStatus { kOk, kNoPoints, kTooLarge };

struct OccupancyGrid {
  GridStatus status = GridStatus::kNoPoints;
  int width = 0, height = 0;
  double resolution_m = 0.05;
  Eigen::Vector2d origin_world = Eigen::Vector2d::Zero();  ///< lower-left corner of cell (0, 0)
  std::vector<float> log_odds;                             ///< row-major, row 0 = smallest y
};

OccupancyGrid BuildOccupancyGrid(const std::vector<WorldScan>& scans, const OccupancyGridConfig& config = {});

/// The map_server image: width × height bytes, first row = largest y.
std::vector<std::uint8_t> MapImage(const OccupancyGrid& grid, const OccupancyGridConfig& config = {});

/// Writes `pgm_path`, its .yaml and .png siblings, each atomically. Throws IoError naming the
/// path; std::invalid_argument for a grid that is not kOk.
void WriteOccupancyMap(const std::filesystem::path& pgm_path, const OccupancyGrid& grid,
                       const OccupancyGridConfig& config = {});

/// 8-bit grey PNG bytes (libpng).
std::string EncodeGreyPng(const std::vector<std::uint8_t>& pixels, int width, int height);

}  // namespace facet::scanmatch
