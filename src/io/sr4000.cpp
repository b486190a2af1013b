// MESA SwissRanger SR4000 ASCII export (SR_3D_View): six `%`-headed sections of W×H values.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"

namespace facet::io {
namespace {

enum Section { kDistance, kX, kY, kAmplitude, kConfidence, kTimeStamp, kSectionCount };
constexpr const char* kSectionNames[kSectionCount] = {"Calibrated Distance", "Calibrated xVector",
                                                      "Calibrated yVector",  "Amplitude",
                                                      "Confidence map",      "time stamp"};

/// Which section a `%` header line opens (by the keyword MESA writes), or kSectionCount.
Section Classify(std::string_view header) {
  auto has = [header](const char* word) { return header.find(word) != std::string_view::npos; };
  if (has("Distance")) return kDistance;
  if (has("xVector")) return kX;
  if (has("yVector")) return kY;
  if (has("Amplitude")) return kAmplitude;
  if (has("Confidence")) return kConfidence;
  if (has("time stamp") || has("additional data")) return kTimeStamp;
  return kSectionCount;
}

bool IsBlank(std::string_view line) {
  for (char c : line)
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

Sr4000Frame ParseSr4000Frame(std::string_view bytes, const std::string& name) {
  detail::TextCursor cur(bytes, name);
  std::vector<double> values[kSectionCount];
  bool seen[kSectionCount] = {};
  std::size_t rows[kSectionCount] = {};
  std::size_t width = 0, height = 0;
  bool height_known = false;
  int current = -1;
  // Closing an image section: the first one fixes the height, the others must match it.
  auto close_section = [&](std::size_t line) {
    if (current < 0 || current == kTimeStamp) return;
    const std::string what = "section '" + std::string(kSectionNames[current]) + "'";
    if (!height_known) {
      if (rows[current] == 0) throw FormatError::AtLine(name, line, what + " has no rows");
      height = rows[current];
      height_known = true;
    } else if (rows[current] != height) {
      throw FormatError::AtLine(
          name, line,
          what + " has " + std::to_string(rows[current]) + " rows, expected " + std::to_string(height));
    }
  };
  while (!cur.AtEnd()) {
    const std::string_view line = cur.NextLine();
    if (!line.empty() && line.front() == '%') {
      const Section s = Classify(line);
      if (s == kSectionCount) cur.FailLine("unknown section '" + std::string(line) + "'");
      if (seen[s]) cur.FailLine("section '" + std::string(kSectionNames[s]) + "' appears twice");
      close_section(cur.last_line());
      seen[s] = true;
      current = s;
      continue;
    }
    if (IsBlank(line)) continue;
    if (current < 0) cur.FailLine("data before the first '%' section header");
    const std::vector<std::string_view> tokens = detail::SplitWhitespace(line);
    if (current == kTimeStamp) {
      if (rows[current] > 0) cur.FailLine("time stamp section has more than one row");
    } else {
      if (width == 0) width = tokens.size();
      if (tokens.size() != width)
        cur.FailLine("row has " + std::to_string(tokens.size()) + " values, expected " +
                     std::to_string(width));
      if (height_known && rows[current] >= height)
        cur.FailLine("section '" + std::string(kSectionNames[current]) + "' has more than " +
                     std::to_string(height) + " rows");
    }
    for (std::string_view t : tokens) {
      double v = 0.0;
      if (!detail::ParseDouble(t, v)) cur.FailLine("not a number: '" + std::string(t) + "'");
      values[current].push_back(v);
    }
    ++rows[current];
  }
  close_section(cur.last_line());
  for (int s = 0; s < kSectionCount; ++s)
    if (!seen[s])
      throw FormatError::AtLine(name, cur.last_line(),
                                "missing section '" + std::string(kSectionNames[s]) + "'");
  if (width == 0 || height == 0) throw FormatError::InFile(name, "no pixel rows");
  if (width > std::numeric_limits<std::uint32_t>::max() || height > std::numeric_limits<std::uint32_t>::max())
    throw FormatError::InFile(name, "image too large");

  Sr4000Frame frame;
  frame.timestamp_ms =
      values[kTimeStamp].empty() ? std::numeric_limits<double>::quiet_NaN() : values[kTimeStamp][0];
  PointCloud& cloud = frame.cloud;
  cloud = PointCloud::Organized(static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height));
  const std::size_t n = cloud.size();
  cloud.intensity.resize(n);
  ExtraField& conf = cloud.AddExtra("confidence", FieldType::kFloat32);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = values[kDistance][i], x = values[kX][i], y = values[kY][i];
    if (std::isfinite(d) && d > 0.0 && std::isfinite(x) && std::isfinite(y))
      cloud.points[i] = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(d));
    cloud.intensity[i] = static_cast<float>(values[kAmplitude][i]);
    conf.values[i] = static_cast<double>(static_cast<float>(values[kConfidence][i]));
  }
  return frame;
}

PointCloud ParseSr4000(std::string_view bytes, const std::string& name) {
  return ParseSr4000Frame(bytes, name).cloud;
}

Sr4000Frame ReadSr4000Frame(const std::filesystem::path& path) {
  return ParseSr4000Frame(ReadWholeFile(path), path.string());
}

PointCloud ReadSr4000(const std::filesystem::path& path) { return ReadSr4000Frame(path).cloud; }

}  // namespace facet::io
