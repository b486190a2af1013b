// 16-bit grey PNG decode/encode with libpng's classic API. libpng reports errors by longjmp, so
// every libpng call lives in a C-style function whose frame holds no object with a destructor;
// the C++ wrappers below turn the status codes into FormatError.
#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "facet/core/error.hpp"
#include "facet/io/depth_image.hpp"
#include "facet/io/label_image.hpp"

namespace facet::io {
namespace {

struct PngStatus {
  char message[256];
};

struct PngMemoryReader {
  const unsigned char* data;
  std::size_t size;
  std::size_t pos;
};

struct PngMemoryWriter {
  unsigned char* data;
  std::size_t size;
  std::size_t capacity;
};

void PngOnError(png_structp png, png_const_charp message) {
  auto* status = static_cast<PngStatus*>(png_get_error_ptr(png));
  std::snprintf(status->message, sizeof(status->message), "%s", message);
  png_longjmp(png, 1);
}

void PngOnWarning(png_structp, png_const_charp) {}

void PngReadFromMemory(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<PngMemoryReader*>(png_get_io_ptr(png));
  if (n > r->size - r->pos) png_error(png, "unexpected end of data");
  std::memcpy(out, r->data + r->pos, n);
  r->pos += n;
}

void PngWriteToMemory(png_structp png, png_bytep in, png_size_t n) {
  auto* w = static_cast<PngMemoryWriter*>(png_get_io_ptr(png));
  if (n > w->capacity - w->size) {
    std::size_t cap = w->capacity == 0 ? 4096 : w->capacity;
    while (cap - w->size < n) cap *= 2;
    auto* grown = static_cast<unsigned char*>(std::realloc(w->data, cap));
    if (grown == nullptr) png_error(png, "out of memory");
    w->data = grown;
    w->capacity = cap;
  }
  std::memcpy(w->data + w->size, in, n);
  w->size += n;
}

void PngFlush(png_structp) {}

/// Decodes into a malloc'd row-major native-endian buffer (*pixels, freed by the caller).
/// Returns false with status->message set on any error.
bool DecodePngC(const unsigned char* data, std::size_t size, std::uint32_t* width, std::uint32_t* height,
                std::uint16_t** pixels, PngStatus* status) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, status, PngOnError, PngOnWarning);
  if (png == nullptr) {
    std::snprintf(status->message, sizeof(status->message), "cannot create libpng reader");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  std::uint16_t* volatile buffer = nullptr;
  png_bytep* volatile rows = nullptr;
  PngMemoryReader reader{data, size, 0};
  if (setjmp(png_jmpbuf(png))) {
    std::free(buffer);
    std::free(rows);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (info == nullptr) png_error(png, "cannot create libpng info");
  png_set_read_fn(png, &reader, PngReadFromMemory);
  png_set_user_limits(png, 65535, 65535);
  png_set_chunk_malloc_max(png, 1u << 24);
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int bit_depth = 0, color_type = 0, interlace = 0;
  png_get_IHDR(png, info, &w, &h, &bit_depth, &color_type, &interlace, nullptr, nullptr);
  if (bit_depth != 16 || color_type != PNG_COLOR_TYPE_GRAY) {
    std::snprintf(status->message, sizeof(status->message),
                  "not a 16-bit single-channel image (bit depth %d, colour type %d)", bit_depth, color_type);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  // Deflate expands at most ~1032:1; a raster the data cannot hold is refused before allocating.
  const std::uint64_t raw = static_cast<std::uint64_t>(h) * (2ull * w + 1);
  if (raw > 1100ull * size + 4096) {
    std::snprintf(status->message, sizeof(status->message), "declared size %ux%u cannot be held in %zu bytes",
                  static_cast<unsigned>(w), static_cast<unsigned>(h), size);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_swap(png);  // PNG stores 16-bit samples big-endian
  if (interlace != PNG_INTERLACE_NONE) png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != 2ull * w) png_error(png, "unexpected row size");
  buffer = static_cast<std::uint16_t*>(std::malloc(static_cast<std::size_t>(w) * h * 2 + 2));
  rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * (h + 1)));
  if (buffer == nullptr || rows == nullptr) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < h; ++y)
    rows[y] = reinterpret_cast<png_bytep>(buffer + static_cast<std::size_t>(y) * w);
  png_read_image(png, rows);
  std::free(rows);
  png_destroy_read_struct(&png, &info, nullptr);
  *width = w;
  *height = h;
  *pixels = buffer;
  return true;
}

/// Encodes a native-endian raster; *out is malloc'd (freed by the caller).
// Encodes rows of `row_bytes` bytes: 16-bit grey (host-order samples, swapped to PNG's big
// endian) or 8-bit RGB.
bool EncodePngC(const unsigned char* pixels, std::uint32_t width, std::uint32_t height, int bit_depth,
                int color_type, std::size_t row_bytes, unsigned char** out, std::size_t* out_size,
                PngStatus* status) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, status, PngOnError, PngOnWarning);
  if (png == nullptr) {
    std::snprintf(status->message, sizeof(status->message), "cannot create libpng writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  PngMemoryWriter writer{nullptr, 0, 0};
  png_bytep* volatile rows = nullptr;
  if (setjmp(png_jmpbuf(png))) {
    std::free(writer.data);
    std::free(rows);
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (info == nullptr) png_error(png, "cannot create libpng info");
  png_set_write_fn(png, &writer, PngWriteToMemory, PngFlush);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);
  rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * (height + 1)));
  if (rows == nullptr) png_error(png, "out of memory");
  for (std::uint32_t y = 0; y < height; ++y) rows[y] = const_cast<png_bytep>(pixels + static_cast<std::size_t>(y) * row_bytes);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  std::free(rows);
  png_destroy_write_struct(&png, &info);
  *out = writer.data;
  *out_size = writer.size;
  return true;
}

std::string TakePngBytes(unsigned char* out, std::size_t size) {
  std::string bytes;
  try {
    bytes.assign(reinterpret_cast<const char*>(out), size);
  } catch (...) {
    std::free(out);
    throw;
  }
  std::free(out);
  return bytes;
}

}  // namespace

Raster16 DecodePng16(std::string_view bytes, const std::string& name) {
  PngStatus status{};
  std::uint32_t w = 0, h = 0;
  std::uint16_t* pixels = nullptr;
  if (!DecodePngC(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), &w, &h, &pixels,
                  &status))
    throw FormatError::InFile(name, std::string("PNG: ") + status.message);
  Raster16 r;
  r.width = w;
  r.height = h;
  try {
    r.pixels.assign(pixels, pixels + static_cast<std::size_t>(w) * h);
  } catch (...) {
    std::free(pixels);
    throw;
  }
  std::free(pixels);
  return r;
}

std::string EncodePng16(const Raster16& raster) {
  if (raster.pixels.size() != static_cast<std::size_t>(raster.width) * raster.height || raster.width == 0 ||
      raster.height == 0)
    throw std::invalid_argument("EncodePng16: raster of " + std::to_string(raster.width) + "x" +
                                std::to_string(raster.height) + " with " +
                                std::to_string(raster.pixels.size()) + " pixels");
  PngStatus status{};
  unsigned char* out = nullptr;
  std::size_t size = 0;
  if (!EncodePngC(reinterpret_cast<const unsigned char*>(raster.pixels.data()), raster.width, raster.height, 16,
                  PNG_COLOR_TYPE_GRAY, 2 * static_cast<std::size_t>(raster.width), &out, &size, &status))
    throw IoError(std::string("PNG encoder: ") + status.message);
  return TakePngBytes(out, size);
}

std::string EncodePngRgb(const RgbImage& image) {
  if (image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height || image.width == 0 ||
      image.height == 0)
    throw std::invalid_argument("EncodePngRgb: image of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " with " + std::to_string(image.rgb.size()) +
                                " bytes");
  PngStatus status{};
  unsigned char* out = nullptr;
  std::size_t size = 0;
  if (!EncodePngC(image.rgb.data(), image.width, image.height, 8, PNG_COLOR_TYPE_RGB,
                  3 * static_cast<std::size_t>(image.width), &out, &size, &status))
    throw IoError(std::string("PNG encoder: ") + status.message);
  return TakePngBytes(out, size);
}

}  // namespace facet::io
