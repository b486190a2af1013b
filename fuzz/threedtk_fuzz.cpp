// libFuzzer target: 3DTK parsers; the first byte picks .3d scan, .pose or .frames.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/threedtk.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        (void)facet::io::Parse3dtkScan(text, "fuzz.3d");
        break;
      case 1:
        (void)facet::io::Parse3dtkPose(text, "fuzz.pose");
        break;
      default:
        (void)facet::io::Parse3dtkFrames(text, "fuzz.frames");
        break;
    }
  } catch (const facet::FormatError&) {
  }
  return 0;
}
