// gzip in memory with zlib, for CARMEN logs: streaming inflate with a hard output cap.
#include <zlib.h>

#include <algorithm>
#include <limits>
#include <string>

#include "facet/core/error.hpp"
#include "facet/io/carmen.hpp"

namespace facet::io {

bool IsGzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string DecompressGzip(std::string_view bytes, const std::string& name, std::size_t max_bytes) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 16) != Z_OK) throw IoError(name + ": zlib inflateInit2 failed");
  std::string out;
  // Grow by chunks as output appears: memory follows what the stream really produces, capped.
  constexpr std::size_t kChunk = 1u << 16;
  std::size_t consumed = 0;
  int rc = Z_OK;
  try {
    while (true) {
      if (zs.avail_in == 0 && consumed < bytes.size()) {
        const std::size_t take =
            std::min<std::size_t>(bytes.size() - consumed, std::numeric_limits<uInt>::max());
        zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + consumed));
        zs.avail_in = static_cast<uInt>(take);
        consumed += take;
      }
      if (out.size() >= max_bytes)
        throw FormatError::InFile(
            name, "gzip stream expands beyond the limit of " + std::to_string(max_bytes) + " bytes");
      const std::size_t room = std::min(kChunk, max_bytes - out.size());
      const std::size_t before = out.size();
      out.resize(before + room);
      zs.next_out = reinterpret_cast<Bytef*>(out.data() + before);
      zs.avail_out = static_cast<uInt>(room);
      rc = inflate(&zs, Z_NO_FLUSH);
      out.resize(before + (room - zs.avail_out));
      if (rc == Z_STREAM_END) {
        const std::size_t unread = (bytes.size() - consumed) + zs.avail_in;
        const std::size_t at = bytes.size() - unread;
        // Concatenated members (gzip -c a b) continue; trailing zero padding ends the file.
        if (unread >= 2 && IsGzip(bytes.substr(at))) {
          inflateReset(&zs);
          continue;
        }
        if (bytes.substr(at).find_first_not_of('\0') != std::string_view::npos)
          throw FormatError::AtByte(name, at, "junk after the gzip stream");
        break;
      }
      if (rc == Z_BUF_ERROR && zs.avail_in == 0 && consumed == bytes.size())
        throw FormatError::AtByte(name, bytes.size(), "gzip stream is truncated");
      if (rc != Z_OK && rc != Z_BUF_ERROR)
        throw FormatError::AtByte(
            name, consumed - zs.avail_in,
            std::string("corrupt gzip data: ") + (zs.msg != nullptr ? zs.msg : "zlib error"));
    }
  } catch (...) {
    inflateEnd(&zs);
    throw;
  }
  inflateEnd(&zs);
  return out;
}

std::string CompressGzip(std::string_view bytes) {
  z_stream zs{};
  if (deflateInit2(&zs, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw IoError("zlib deflateInit2 failed");
  std::string out;
  std::size_t consumed = 0;
  int rc = Z_OK;
  do {
    if (zs.avail_in == 0 && consumed < bytes.size()) {
      const std::size_t take = std::min<std::size_t>(bytes.size() - consumed, 1u << 30);
      zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + consumed));
      zs.avail_in = static_cast<uInt>(take);
      consumed += take;
    }
    const std::size_t before = out.size();
    out.resize(before + (1u << 16));
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + before);
    zs.avail_out = 1u << 16;
    rc = deflate(&zs, consumed == bytes.size() ? Z_FINISH : Z_NO_FLUSH);
    out.resize(out.size() - zs.avail_out);
  } while (rc != Z_STREAM_END && rc != Z_STREAM_ERROR);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw IoError("zlib deflate failed");
  return out;
}

}  // namespace facet::io
