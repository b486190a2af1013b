// libFuzzer target: 16-bit PNG / TIFF decoders from memory (chosen by magic bytes), then the
// back-projection of what decodes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/depth_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const facet::io::Raster16 r =
        facet::io::DecodeDepthRaster(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
    facet::io::DepthImageMeta meta;
    meta.intrinsics.fx = meta.intrinsics.fy = 100.0;
    meta.intrinsics.cx = meta.intrinsics.cy = 2.0;
    meta.radial = size % 2 == 1;
    (void)facet::io::DepthRasterToCloud(r, meta, "fuzz");
  } catch (const facet::FormatError&) {
  }
  return 0;
}
