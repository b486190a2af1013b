// libFuzzer target: KITTI .bin, plain and organized (ring count from the first byte).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/text_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)facet::io::ParseKittiBin(bytes, "fuzz");
  } catch (const facet::FormatError&) {
  }
  if (size == 0) return 0;
  try {
    (void)facet::io::ParseKittiBinOrganized(bytes.substr(1), "fuzz",
                                            static_cast<std::uint32_t>(data[0] % 64) + 1);
  } catch (const facet::FormatError&) {
  }
  return 0;
}
