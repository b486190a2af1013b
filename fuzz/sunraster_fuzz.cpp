// libFuzzer target: the Sun rasterfile (SegComp) decoder. Only FormatError may escape as a
// controlled outcome; anything else (crash, sanitizer report, other exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/segcomp_raster.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    facet::io::ParseSunRaster(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ras");
  } catch (const facet::FormatError&) {
  }
  return 0;
}
