// Oakland 3-D (CMU, CVPR 2009) `.xyz_label_conf`: `x y z label confidence` per line.
#include <charconv>
#include <limits>
#include <string>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"

namespace facet::io {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Parses whitespace-separated numbers of one line in place (no token vector: these files hold
/// 100 000 lines each). Returns the count found; stops after `max` (then more = true).
template <typename Fn>
std::size_t ScanNumbers(std::string_view line, std::size_t max, bool& more, Fn&& on_token) {
  std::size_t n = 0;
  const char* p = line.data();
  const char* end = p + line.size();
  more = false;
  while (true) {
    while (p < end && IsSpace(*p)) ++p;
    if (p == end) return n;
    const char* start = p;
    while (p < end && !IsSpace(*p)) ++p;
    if (n == max) {
      more = true;
      return n;
    }
    on_token(n++, std::string_view(start, static_cast<std::size_t>(p - start)));
  }
}

}  // namespace

PointCloud ParseOakland(std::string_view bytes, const std::string& name) {
  detail::TextCursor cur(bytes, name);
  PointCloud cloud;
  ExtraField confidence{"confidence", FieldType::kInt32, 1, {}};
  // A data line has at least 10 bytes ("0 0 0 0 0\n"): reserve what the size justifies.
  const std::size_t guess = bytes.size() / 24;
  cloud.points.reserve(guess);
  cloud.labels.reserve(guess);
  confidence.values.reserve(guess);
  while (!cur.AtEnd()) {
    const std::string_view line = cur.NextLine();
    std::size_t first = 0;
    while (first < line.size() && IsSpace(line[first])) ++first;
    if (first == line.size() || line[first] == '#') continue;
    double xyz[3] = {0, 0, 0};
    std::int64_t ints[2] = {0, 0};
    bool more = false;
    const std::size_t n = ScanNumbers(line, 5, more, [&](std::size_t i, std::string_view tok) {
      const bool ok = i < 3 ? detail::ParseDouble(tok, xyz[i]) : detail::ParseInt(tok, ints[i - 3]);
      if (!ok)
        cur.FailLine(std::string(i < 3    ? "coordinate"
                                 : i == 3 ? "label"
                                          : "confidence") +
                     " is not a" + (i < 3 ? " number" : "n integer") + ": '" + std::string(tok) + "'");
    });
    if (n != 5 || more)
      cur.FailLine("expected 5 columns (x y z label confidence), found " +
                   std::string(more ? "more" : std::to_string(n)));
    if (ints[0] < 0 || ints[0] > std::numeric_limits<std::uint32_t>::max())
      cur.FailLine("label " + std::to_string(ints[0]) + " is out of range");
    if (ints[1] < std::numeric_limits<std::int32_t>::min() ||
        ints[1] > std::numeric_limits<std::int32_t>::max())
      cur.FailLine("confidence " + std::to_string(ints[1]) + " is out of range");
    cloud.points.emplace_back(static_cast<float>(xyz[0]), static_cast<float>(xyz[1]),
                              static_cast<float>(xyz[2]));
    cloud.labels.push_back(static_cast<std::uint32_t>(ints[0]));
    confidence.values.push_back(static_cast<double>(ints[1]));
  }
  if (cloud.points.size() > std::numeric_limits<std::uint32_t>::max())
    throw FormatError::InFile(name, "more than 2^32-1 points");
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  cloud.extra.push_back(std::move(confidence));
  return cloud;
}

PointCloud ReadOakland(const std::filesystem::path& path) {
  return ParseOakland(ReadWholeFile(path), path.string());
}

}  // namespace facet::io
