// 16-bit single-sample TIFF decode/encode with libtiff over an in-memory buffer. libtiff reports
// errors through per-handle handlers (TIFFOpenOptions), so nothing is printed and no global
// handler is touched.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "facet/core/error.hpp"
#include "facet/io/depth_image.hpp"

namespace facet::io {
namespace {

/// Bytes libtiff reads from (decode) or writes to (encode); pos may run past size when seeking.
struct TiffMemory {
  std::string data;        // encode: the growing file
  std::string_view input;  // decode: the file
  bool writing = false;
  std::uint64_t pos = 0;
  std::string first_error;
};

std::string_view Bytes(const TiffMemory& m) { return m.writing ? std::string_view(m.data) : m.input; }

tmsize_t TiffRead(thandle_t h, void* buf, tmsize_t n) {
  auto* m = static_cast<TiffMemory*>(h);
  const std::string_view bytes = Bytes(*m);
  if (n < 0 || m->pos >= bytes.size()) return 0;
  const std::uint64_t count = std::min<std::uint64_t>(static_cast<std::uint64_t>(n), bytes.size() - m->pos);
  std::memcpy(buf, bytes.data() + m->pos, count);
  m->pos += count;
  return static_cast<tmsize_t>(count);
}

tmsize_t TiffWrite(thandle_t h, void* buf, tmsize_t n) {
  auto* m = static_cast<TiffMemory*>(h);
  if (!m->writing || n < 0) return -1;
  try {
    const std::uint64_t end = m->pos + static_cast<std::uint64_t>(n);
    if (end > m->data.size()) m->data.resize(end);
    std::memcpy(m->data.data() + m->pos, buf, static_cast<std::size_t>(n));
    m->pos = end;
    return n;
  } catch (...) {
    return -1;  // no exception may cross libtiff's C frames
  }
}

toff_t TiffSeek(thandle_t h, toff_t off, int whence) {
  auto* m = static_cast<TiffMemory*>(h);
  const std::uint64_t size = Bytes(*m).size();
  std::uint64_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->pos : size;
  const auto delta = static_cast<std::int64_t>(off);  // SEEK_CUR / SEEK_END pass negative offsets this way
  if (whence == SEEK_SET) {
    m->pos = off;
  } else {
    if (delta < 0 && static_cast<std::uint64_t>(-delta) > base) return static_cast<toff_t>(-1);
    m->pos = base + static_cast<std::uint64_t>(delta);
  }
  if (m->pos > (1ull << 40)) return static_cast<toff_t>(-1);
  return m->pos;
}

int TiffClose(thandle_t) { return 0; }
toff_t TiffSize(thandle_t h) { return Bytes(*static_cast<TiffMemory*>(h)).size(); }
int TiffMap(thandle_t, void**, toff_t*) { return 0; }
void TiffUnmap(thandle_t, void*, toff_t) {}

int TiffOnError(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
  auto* m = static_cast<TiffMemory*>(user);
  if (m->first_error.empty()) {
    char buf[512];
    std::vsnprintf(buf, sizeof(buf), fmt, ap);
    m->first_error = std::string(module != nullptr ? module : "libtiff") + ": " + buf;
  }
  return 1;  // handled: the global handler is not called
}

int TiffOnWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffHandle = std::unique_ptr<TIFF, TiffCloser>;

TiffHandle Open(TiffMemory& m, const char* name, const char* mode, std::uint64_t max_alloc) {
  TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
  if (opts == nullptr) return nullptr;
  TIFFOpenOptionsSetErrorHandlerExtR(opts, TiffOnError, &m);
  TIFFOpenOptionsSetWarningHandlerExtR(opts, TiffOnWarning, &m);
  TIFFOpenOptionsSetMaxSingleMemAlloc(opts, static_cast<tmsize_t>(max_alloc));
  TIFF* t = TIFFClientOpenExt(name, mode, &m, TiffRead, TiffWrite, TiffSeek, TiffClose, TiffSize, TiffMap,
                              TiffUnmap, opts);
  TIFFOpenOptionsFree(opts);
  return TiffHandle(t);
}

}  // namespace

Raster16 DecodeTiff16(std::string_view bytes, const std::string& name) {
  TiffMemory m;
  m.input = bytes;
  auto fail = [&](const std::string& what) -> FormatError {
    return FormatError::InFile(name,
                               "TIFF: " + what + (m.first_error.empty() ? "" : " (" + m.first_error + ")"));
  };
  // No strip of a real file decompresses beyond ~4096:1 (LZW); cap libtiff's buffers accordingly.
  TiffHandle tif = Open(m, name.c_str(), "rm", std::max<std::uint64_t>(1u << 20, 4096ull * bytes.size()));
  if (!tif) throw fail("not a readable TIFF");
  std::uint32_t w = 0, h = 0;
  std::uint16_t bits = 0, samples = 1, format = SAMPLEFORMAT_UINT;
  if (TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w) != 1 ||
      TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h) != 1)
    throw fail("missing image size");
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &format);
  if (bits != 16 || samples != 1)
    throw fail("not a 16-bit single-sample image (" + std::to_string(bits) + " bits, " +
               std::to_string(samples) + " samples)");
  if (format != SAMPLEFORMAT_UINT) throw fail("16-bit samples are not unsigned integers");
  if (TIFFIsTiled(tif.get())) throw fail("tiled images are not supported");
  if (w == 0 || h == 0) throw fail("empty image");
  if (static_cast<std::uint64_t>(w) * h * 2 > 4096ull * bytes.size() + 4096)
    throw fail("declared size " + std::to_string(w) + "x" + std::to_string(h) + " cannot be held in " +
               std::to_string(bytes.size()) + " bytes");
  if (TIFFScanlineSize64(tif.get()) != 2ull * w) throw fail("unexpected scanline size");
  Raster16 r;
  r.width = w;
  r.height = h;
  r.pixels.resize(static_cast<std::size_t>(w) * h);
  for (std::uint32_t y = 0; y < h; ++y)
    if (TIFFReadScanline(tif.get(), r.pixels.data() + static_cast<std::size_t>(y) * w, y, 0) != 1)
      throw fail("cannot decode row " + std::to_string(y));
  return r;
}

std::string EncodeTiff16(const Raster16& raster) {
  if (raster.pixels.size() != static_cast<std::size_t>(raster.width) * raster.height || raster.width == 0 ||
      raster.height == 0)
    throw std::invalid_argument("EncodeTiff16: raster of " + std::to_string(raster.width) + "x" +
                                std::to_string(raster.height) + " with " +
                                std::to_string(raster.pixels.size()) + " pixels");
  TiffMemory m;
  m.writing = true;
  {
    TiffHandle tif = Open(m, "encoder", "wl", std::numeric_limits<std::uint32_t>::max());
    if (!tif) throw IoError("TIFF encoder: cannot open (" + m.first_error + ")");
    TIFF* t = tif.get();
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, raster.width);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, raster.height);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
    TIFFSetField(t, TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL);
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(t, 0));
    std::vector<std::uint16_t> row(raster.width);  // libtiff may modify the row (predictor)
    for (std::uint32_t y = 0; y < raster.height; ++y) {
      std::memcpy(row.data(), raster.pixels.data() + static_cast<std::size_t>(y) * raster.width,
                  raster.width * 2ull);
      if (TIFFWriteScanline(t, row.data(), y, 0) != 1) throw IoError("TIFF encoder: " + m.first_error);
    }
    if (TIFFWriteDirectory(t) != 1) throw IoError("TIFF encoder: " + m.first_error);
  }
  return std::move(m.data);
}

}  // namespace facet::io
