// PCD payload decoding: ascii (line per point), binary (point-major records) and
// binary_compressed (LZF, field-major). Sizes are checked against the bytes present before
// anything is allocated.
#include <lzf.h>

#include <memory>

#include "detail/text_cursor.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"
#include "pcd_internal.hpp"

namespace facet::io {
namespace {

using detail::Column;
using detail::PcdHeader;

// LZF emits at most 264 output bytes per 3 input bytes (a back reference of maximal length).
constexpr std::uint64_t kLzfMaxRatio = 88;

std::uint64_t PayloadBytes(const PcdHeader& h, const std::string& name) {
  std::uint64_t total = 0;
  if (__builtin_mul_overflow(h.points, h.point_size, &total))
    throw FormatError::AtByte(name, h.data_offset, "POINTS × point size overflows");
  return total;
}

void DecodeBinary(const PcdHeader& h, std::string_view payload, const std::string& name, PointCloud& cloud) {
  const std::uint64_t need = PayloadBytes(h, name);
  if (payload.size() < need)
    throw FormatError::AtByte(name, h.data_offset + payload.size(),
                              "binary payload truncated: " + std::to_string(h.points) + " points × " +
                                  std::to_string(h.point_size) + " bytes need " + std::to_string(need) +
                                  " bytes after the header at byte " + std::to_string(h.data_offset) + ", " +
                                  std::to_string(payload.size()) + " present");
  std::vector<Column> columns = h.columns;
  detail::BindColumns(columns, detail::Naming::kPcd, h.points, cloud);
  for (const Column& c : columns) {
    const std::size_t elem = detail::ScalarSize(c.type);
    for (std::uint32_t k = 0; k < c.count && c.target != detail::Target::kSkip; ++k)
      detail::DecodeColumn(c, k, payload.data() + c.offset + k * elem, h.point_size, h.points, false, cloud);
  }
}

void DecodeCompressed(const PcdHeader& h, std::string_view payload, const std::string& name, PointCloud& cloud) {
  if (payload.size() < 8)
    throw FormatError::AtByte(name, h.data_offset,
                              "binary_compressed payload needs 8 size bytes, " + std::to_string(payload.size()) +
                                  " present");
  const auto compressed = detail::LoadLE<std::uint32_t>(payload.data());
  const auto uncompressed = detail::LoadLE<std::uint32_t>(payload.data() + 4);
  const std::uint64_t need = PayloadBytes(h, name);
  if (compressed > payload.size() - 8)
    throw FormatError::AtByte(name, h.data_offset,
                              "compressed size " + std::to_string(compressed) + " exceeds the " +
                                  std::to_string(payload.size() - 8) + " bytes left in the file");
  if (uncompressed != need)
    throw FormatError::AtByte(name, h.data_offset + 4,
                              "uncompressed size " + std::to_string(uncompressed) + " != POINTS " +
                                  std::to_string(h.points) + " × point size " + std::to_string(h.point_size));
  if (uncompressed > static_cast<std::uint64_t>(compressed) * kLzfMaxRatio)
    throw FormatError::AtByte(name, h.data_offset,
                              "uncompressed size " + std::to_string(uncompressed) + " cannot come from " +
                                  std::to_string(compressed) + " LZF bytes");
  std::unique_ptr<char[]> buffer;
  if (uncompressed > 0) {
    buffer = std::make_unique_for_overwrite<char[]>(uncompressed);
    const unsigned got = lzf_decompress(payload.data() + 8, compressed, buffer.get(), uncompressed);
    if (got != uncompressed)
      throw FormatError::AtByte(name, h.data_offset + 8,
                                "LZF data is corrupt (decompressed " + std::to_string(got) + " of " +
                                    std::to_string(uncompressed) + " bytes)");
  }
  std::vector<Column> columns = h.columns;
  detail::BindColumns(columns, detail::Naming::kPcd, h.points, cloud);
  if (buffer == nullptr) return;  // no points: nothing to decode (and no pointer arithmetic on null)
  for (const Column& c : columns) {
    const std::size_t elem = detail::ScalarSize(c.type);
    const char* field = buffer.get() + h.points * c.offset;  // field-major: all points of a field
    for (std::uint32_t k = 0; k < c.count && c.target != detail::Target::kSkip; ++k)
      detail::DecodeColumn(c, k, field + k * elem, elem * c.count, h.points, false, cloud);
  }
}

bool Blank(std::string_view line) {
  for (char ch : line)
    if (!std::isspace(static_cast<unsigned char>(ch))) return false;
  return true;
}

void DecodeAscii(const PcdHeader& h, std::string_view bytes, const std::string& name, PointCloud& cloud) {
  const std::string_view payload = bytes.substr(h.data_offset);
  // Each value takes at least one character and one separator.
  if (h.points > 0 && h.points > (payload.size() + 1) / (2 * h.values_per_point))
    throw FormatError::AtLine(name, h.data_line,
                              "ascii payload too short: " + std::to_string(h.points) + " points of " +
                                  std::to_string(h.values_per_point) + " values cannot fit in " +
                                  std::to_string(payload.size()) + " bytes");
  std::vector<Column> columns = h.columns;
  detail::BindColumns(columns, detail::Naming::kPcd, h.points, cloud);
  struct Slot {
    std::uint32_t column;
    std::uint32_t k;
  };
  std::vector<Slot> slots;
  slots.reserve(h.points > 0 ? h.values_per_point : 0);
  for (std::uint32_t c = 0; c < columns.size() && h.points > 0; ++c)
    for (std::uint32_t k = 0; k < columns[c].count; ++k) slots.push_back({c, k});

  detail::TextCursor cur(bytes, name);
  cur.Skip(h.data_offset);
  // TextCursor counts lines from the start of its data; keep the file's numbering.
  const std::size_t line_shift = h.data_line - 1;
  std::size_t i = 0;
  while (i < h.points) {
    if (cur.AtEnd())
      throw FormatError::AtLine(name, cur.line() + line_shift,
                                "ascii payload ends after " + std::to_string(i) + " of " +
                                    std::to_string(h.points) + " points");
    const std::string_view line = cur.NextLine();
    const std::size_t line_no = cur.last_line() + line_shift;
    if (Blank(line)) continue;
    std::size_t t = 0, pos = 0;
    while (true) {
      while (pos < line.size() && std::isspace(static_cast<unsigned char>(line[pos]))) ++pos;
      if (pos >= line.size()) break;
      const std::size_t start = pos;
      while (pos < line.size() && !std::isspace(static_cast<unsigned char>(line[pos]))) ++pos;
      const std::string_view token = line.substr(start, pos - start);
      if (t < slots.size()) {
        const Column& c = columns[slots[t].column];
        if (c.target != detail::Target::kSkip && !detail::DecodeToken(c, slots[t].k, i, token, cloud))
          throw FormatError::AtLine(name, line_no,
                                    "'" + std::string(token.substr(0, 40)) + "' is not a valid " +
                                        detail::PcdTypeLetter(c.type) + " " +
                                        std::to_string(detail::ScalarSize(c.type)) + " value for field " + c.name);
      }
      ++t;
    }
    if (t != slots.size())
      throw FormatError::AtLine(name, line_no,
                                "expected " + std::to_string(slots.size()) + " values, found " + std::to_string(t));
    ++i;
  }
  while (!cur.AtEnd())
    if (!Blank(cur.NextLine()))
      throw FormatError::AtLine(name, cur.last_line() + line_shift,
                                "more data lines than POINTS " + std::to_string(h.points));
}

}  // namespace

PointCloud ParsePcd(std::string_view bytes, const std::string& name) {
  const PcdHeader h = detail::ParsePcdHeader(bytes, name);
  PointCloud cloud;
  switch (h.encoding) {
    case PcdEncoding::kAscii: DecodeAscii(h, bytes, name, cloud); break;
    case PcdEncoding::kBinary: DecodeBinary(h, bytes.substr(h.data_offset), name, cloud); break;
    case PcdEncoding::kBinaryCompressed: DecodeCompressed(h, bytes.substr(h.data_offset), name, cloud); break;
  }
  cloud.width = h.width;
  cloud.height = h.height;
  cloud.sensor_pose = h.viewpoint;
  return cloud;
}

PointCloud ReadPcd(const std::filesystem::path& path) { return ParsePcd(ReadWholeFile(path), path.string()); }

}  // namespace facet::io
