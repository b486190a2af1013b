#pragma once
// The neighbourhood options that the growing methods share, validated in one place.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace facet::detail {

/// Throws std::invalid_argument naming `owner`.field when cell_size_px is not 0 or 2..8, or
/// max_neighbors is not 1..64.
inline void ValidateNeighborhoodOptions(const char* owner, std::uint32_t cell_size_px, std::size_t max_neighbors) {
  if (cell_size_px == 1 || cell_size_px > 8)
    throw std::invalid_argument(std::string(owner) + ".cell_size_px must be 0 or in 2..8, got " +
                                std::to_string(cell_size_px));
  if (max_neighbors < 1 || max_neighbors > 64)
    throw std::invalid_argument(std::string(owner) + ".max_neighbors must be in 1..64, got " +
                                std::to_string(max_neighbors));
}

}  // namespace facet::detail
