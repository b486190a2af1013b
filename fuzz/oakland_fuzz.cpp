// libFuzzer target: ParseOakland on arbitrary bytes; only FormatError is an expected outcome.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/text_formats.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)facet::io::ParseOakland(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const facet::FormatError&) {
  }
  return 0;
}
