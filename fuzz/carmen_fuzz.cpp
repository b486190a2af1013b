// libFuzzer target: CARMEN log text parser and the gzip path (inflate capped at 8 MiB).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facet/core/error.hpp"
#include "facet/io/carmen.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)facet::io::DecodeCarmenLog(bytes, "fuzz.log", std::size_t{8} << 20);
  } catch (const facet::FormatError&) {
  }
  return 0;
}
