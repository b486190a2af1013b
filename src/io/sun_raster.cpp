#include <algorithm>
#include <cmath>
#include <limits>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/segcomp_raster.hpp"

namespace facet::io {
namespace {

constexpr std::uint32_t kMagic = 0x59a66a95u;
constexpr std::uint32_t kTypeOld = 0, kTypeStandard = 1, kTypeByteEncoded = 2;

/// Undoes the byte-encoded RLE: 0x80 0x00 = one 0x80; 0x80 n v = n+1 copies of v.
std::string DecodeRle(std::string_view in, std::size_t expected, const std::string& name, std::size_t base) {
  std::string out;
  out.reserve(expected);
  std::size_t i = 0;
  while (i < in.size() && out.size() < expected) {
    const auto c = static_cast<unsigned char>(in[i]);
    if (c != 0x80) {
      out.push_back(static_cast<char>(c));
      ++i;
      continue;
    }
    if (i + 1 >= in.size()) throw FormatError::AtByte(name, base + i, "truncated RLE escape");
    const auto n = static_cast<unsigned char>(in[i + 1]);
    if (n == 0) {
      out.push_back(static_cast<char>(0x80));
      i += 2;
      continue;
    }
    if (i + 2 >= in.size()) throw FormatError::AtByte(name, base + i, "truncated RLE run");
    const std::size_t run = std::min<std::size_t>(n + 1u, expected - out.size());
    out.append(run, in[i + 2]);
    i += 3;
  }
  if (out.size() < expected)
    throw FormatError::AtByte(name, base + in.size(),
                              "RLE data decodes to " + std::to_string(out.size()) + " of " +
                                  std::to_string(expected) + " bytes");
  return out;
}

}  // namespace

SunRaster ParseSunRaster(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 32) throw FormatError::AtByte(name, bytes.size(), "file shorter than the 32-byte Sun raster header");
  std::uint32_t h[8];
  for (int k = 0; k < 8; ++k) h[k] = detail::LoadBE<std::uint32_t>(bytes.data() + 4 * k);
  if (h[0] != kMagic) throw FormatError::AtByte(name, 0, "not a Sun rasterfile (bad magic number)");
  SunRaster r;
  r.width = h[1];
  r.height = h[2];
  r.depth = h[3];
  const std::uint32_t type = h[5], maptype = h[6], maplength = h[7];
  if (r.width == 0 || r.height == 0 || r.width > 65536 || r.height > 65536)
    throw FormatError::AtByte(name, 4, "absurd image size " + std::to_string(r.width) + "x" + std::to_string(r.height));
  if (r.depth != 8 && r.depth != 16)
    throw FormatError::AtByte(name, 12, "unsupported depth " + std::to_string(r.depth) + " (8 or 16 bits)");
  if (type != kTypeOld && type != kTypeStandard && type != kTypeByteEncoded)
    throw FormatError::AtByte(name, 20, "unsupported raster type " + std::to_string(type));
  if (maptype > 2) throw FormatError::AtByte(name, 24, "unknown colour map type " + std::to_string(maptype));
  if (maplength > bytes.size() - 32) throw FormatError::AtByte(name, 28, "colour map longer than the file");
  const std::size_t bytes_per_pixel = r.depth / 8;
  const std::size_t row_bytes = (r.width * bytes_per_pixel + 1) / 2 * 2;  // rows padded to 16 bits
  const std::size_t image_bytes = row_bytes * r.height;
  const std::size_t data_start = 32 + maplength;
  std::string_view data = bytes.substr(data_start);
  std::string decoded;
  if (type == kTypeByteEncoded) {
    // An RLE triple expands to at most 256 bytes: refuse claims the file cannot back.
    if (image_bytes / 256 > data.size())
      throw FormatError::AtByte(name, data_start, "RLE data far too short for the image size");
    decoded = DecodeRle(data, image_bytes, name, data_start);
    data = decoded;
  } else if (data.size() < image_bytes) {
    throw FormatError::AtByte(name, bytes.size(),
                              "image data truncated: " + std::to_string(data.size()) + " of " +
                                  std::to_string(image_bytes) + " bytes");
  }
  r.pixels.resize(static_cast<std::size_t>(r.width) * r.height);
  for (std::uint32_t v = 0; v < r.height; ++v) {
    const char* row = data.data() + v * row_bytes;
    for (std::uint32_t u = 0; u < r.width; ++u)
      r.pixels[static_cast<std::size_t>(v) * r.width + u] =
          r.depth == 8 ? static_cast<unsigned char>(row[u]) : detail::LoadBE<std::uint16_t>(row + 2 * u);
  }
  return r;
}

SunRaster ReadSunRaster(const std::filesystem::path& path) {
  const std::string bytes = ReadWholeFile(path);
  return ParseSunRaster(bytes, path.string());
}

std::string EncodeSunRaster(const SunRaster& r) {
  if (r.depth != 8 && r.depth != 16) throw std::invalid_argument("EncodeSunRaster: depth must be 8 or 16");
  if (r.pixels.size() != static_cast<std::size_t>(r.width) * r.height)
    throw std::invalid_argument("EncodeSunRaster: pixel count does not match width x height");
  const std::size_t bpp = r.depth / 8;
  const std::size_t row_bytes = (r.width * bpp + 1) / 2 * 2;
  std::string out(32 + row_bytes * r.height, '\0');
  const std::uint32_t header[8] = {kMagic, r.width, r.height, r.depth,
                                   static_cast<std::uint32_t>(row_bytes * r.height), kTypeStandard, 0, 0};
  auto put_be = [&out](std::size_t at, std::uint32_t value, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) out[at + k] = static_cast<char>((value >> (8 * (n - 1 - k))) & 0xffu);
  };
  for (int k = 0; k < 8; ++k) put_be(4 * static_cast<std::size_t>(k), header[k], 4);
  const std::uint32_t max_value = r.depth == 8 ? 0xffu : 0xffffu;
  for (std::uint32_t v = 0; v < r.height; ++v)
    for (std::uint32_t u = 0; u < r.width; ++u) {
      const std::uint32_t value = std::min(r.pixels[static_cast<std::size_t>(v) * r.width + u], max_value);
      put_be(32 + v * row_bytes + u * bpp, value, bpp);
    }
  return out;
}

void WriteSunRaster(const std::filesystem::path& path, const SunRaster& raster) {
  WriteFileAtomically(path, EncodeSunRaster(raster));
}

PointCloud ReadSegCompImage(const std::filesystem::path& path) {
  const SunRaster r = ReadSunRaster(path);
  PointCloud cloud = PointCloud::Organized(r.width, r.height);
  cloud.frame_id = "raster";
  const std::string ext = path.extension().string();
  const bool is_range = ext == ".range";
  if (!is_range) cloud.labels.assign(cloud.size(), 0);
  for (std::uint32_t v = 0; v < r.height; ++v)
    for (std::uint32_t u = 0; u < r.width; ++u) {
      const std::size_t i = cloud.Index(u, v);
      const auto value = r.pixels[i];
      if (is_range) {
        if (value != 0) cloud.points[i] = {static_cast<float>(u), static_cast<float>(v), static_cast<float>(value)};
      } else {
        cloud.points[i] = {static_cast<float>(u), static_cast<float>(v), 0.0f};
        cloud.labels[i] = value;
      }
    }
  return cloud;
}

}  // namespace facet::io
