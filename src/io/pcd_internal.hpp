#pragma once
// Internal to the PCD codec: the parsed and validated header.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/pose.hpp"
#include "facet/io/pcd.hpp"
#include "pcd_columns.hpp"

namespace facet::io::detail {

struct PcdHeader {
  std::vector<Column> columns;  ///< offsets set for the point-major layout
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::uint64_t points = 0;
  std::uint64_t point_size = 0;    ///< bytes of one point-major record
  std::uint64_t values_per_point = 0;  ///< sum of COUNT (ascii tokens per line)
  Pose3 viewpoint;
  PcdEncoding encoding = PcdEncoding::kAscii;
  std::size_t data_offset = 0;     ///< first payload byte
  std::size_t data_line = 0;       ///< 1-based line number of the first ascii payload line
};

/// Parses and validates the header (see pcd.hpp); throws FormatError naming the header line.
PcdHeader ParsePcdHeader(std::string_view bytes, const std::string& name);

}  // namespace facet::io::detail
