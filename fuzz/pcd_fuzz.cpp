// libFuzzer target: PCD parser (every encoding). Whatever parses must be a consistent cloud that
// encodes and parses again; only FormatError may come out of the parser.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/pcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  facet::PointCloud cloud;
  try {
    cloud = facet::io::ParsePcd(bytes, "fuzz.pcd");
  } catch (const facet::FormatError&) {
    return 0;
  }
  cloud.CheckConsistent();  // throws std::invalid_argument (a bug) when the reader built a bad cloud
  if (cloud.size() <= 4096) {
    // Round trip: our own output must always parse back to the same size.
    const facet::PointCloud again =
        facet::io::ParsePcd(facet::io::EncodePcd(cloud, facet::io::PcdEncoding::kBinaryCompressed), "again.pcd");
    if (again.size() != cloud.size() || again.extra.size() != cloud.extra.size()) __builtin_trap();
  }
  return 0;
}
