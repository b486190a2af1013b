#pragma once
// FNV-1a over a segmentation's labels and the bits of each plane's normal and d (and, with
// `point_counts`, its point count): equal hashes, (almost surely) equal segmentations. The planes
// benches print it so that a speed change can show it left the results alone.
#include <bit>
#include <cstdint>

#include "facet/segmentation/segmentation_result.hpp"

namespace facet::bench {

inline std::uint64_t SegmentationHash(const SegmentationResult& r, bool point_counts) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](std::uint64_t v, int bytes) {
    for (int b = 0; b < bytes; ++b) h = (h ^ ((v >> (8 * b)) & 0xFFu)) * 0x100000001b3ull;
  };
  for (std::uint32_t l : r.labels) mix(l, 4);
  for (const SegmentedPlane& p : r.planes) {
    for (int a = 0; a < 3; ++a) mix(std::bit_cast<std::uint64_t>(p.plane.normal[a]), 8);
    mix(std::bit_cast<std::uint64_t>(p.plane.d), 8);
    if (point_counts) mix(p.point_count, 8);
  }
  return h;
}

}  // namespace facet::bench
