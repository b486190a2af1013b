// XYZ / CSV point lists: one point per line, columns separated by whitespace or commas.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"

namespace facet::io {
namespace {

using detail::ParseDouble;
using detail::TextCursor;

bool IsBlank(std::string_view line) {
  return std::all_of(line.begin(), line.end(),
                     [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// Splits a data or header line: on commas when it has any (empty cells are kept, so that the
/// column count check catches them), else on whitespace.
void SplitColumns(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  if (line.find(',') == std::string_view::npos) {
    out = detail::SplitWhitespace(line);
    return;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// Where a column's values go.
enum class Sink { kX, kY, kZ, kIntensity, kNormalX, kNormalY, kNormalZ, kLabel, kRgba, kRing, kTime, kExtra };

struct Column {
  Sink sink = Sink::kExtra;
  std::string name;
  std::size_t extra_index = 0;
};

Sink SinkForName(const std::string& lower) {
  static constexpr std::pair<const char*, Sink> kNames[] = {{"x", Sink::kX},
                                                            {"y", Sink::kY},
                                                            {"z", Sink::kZ},
                                                            {"intensity", Sink::kIntensity},
                                                            {"normal_x", Sink::kNormalX},
                                                            {"normal_y", Sink::kNormalY},
                                                            {"normal_z", Sink::kNormalZ},
                                                            {"label", Sink::kLabel},
                                                            {"rgba", Sink::kRgba},
                                                            {"ring", Sink::kRing},
                                                            {"time", Sink::kTime}};
  for (const auto& [n, s] : kNames)
    if (lower == n) return s;
  return Sink::kExtra;
}

std::vector<Column> ColumnsFromNames(const std::vector<std::string_view>& names, const TextCursor& cur) {
  std::vector<Column> cols;
  std::vector<Sink> seen;
  for (std::string_view n : names) {
    if (n.empty()) cur.FailLine("empty column name in header");
    const Sink s = SinkForName(Lower(n));
    if (s != Sink::kExtra && std::find(seen.begin(), seen.end(), s) != seen.end())
      cur.FailLine("column '" + std::string(n) + "' appears twice in header");
    seen.push_back(s);
    cols.push_back({s, std::string(n), 0});
  }
  for (Sink need : {Sink::kX, Sink::kY, Sink::kZ})
    if (std::find(seen.begin(), seen.end(), need) == seen.end())
      cur.FailLine("header has no x, y and z columns");
  return cols;
}

std::vector<Column> DefaultColumns(std::size_t n) {
  std::vector<Column> cols{{Sink::kX, "x", 0}, {Sink::kY, "y", 0}, {Sink::kZ, "z", 0}};
  for (std::size_t i = 3; i < n; ++i)
    cols.push_back(i == 3 ? Column{Sink::kIntensity, "intensity", 0}
                          : Column{Sink::kExtra, "col" + std::to_string(i), 0});
  return cols;
}

bool HasSink(const std::vector<Column>& cols, Sink s) {
  return std::any_of(cols.begin(), cols.end(), [s](const Column& c) { return c.sink == s; });
}

/// Integer-valued column: exact, non-negative, below `max`.
template <typename T>
T ToUnsigned(double v, double max, const TextCursor& cur, const std::string& column) {
  if (!(v >= 0.0 && v <= max && std::floor(v) == v))
    cur.FailLine("column '" + column + "' needs an integer in [0, " +
                 std::to_string(static_cast<std::uint64_t>(max)) + "]");
  return static_cast<T>(v);
}

}  // namespace

PointCloud ParseXyz(std::string_view bytes, const std::string& name) {
  TextCursor cur(bytes, name);
  PointCloud cloud;
  std::vector<Column> cols;
  std::vector<std::string_view> tokens;
  bool have_columns = false;
  bool plain_header = false;
  while (!cur.AtEnd()) {
    const std::string_view line = cur.NextLine();
    if (IsBlank(line)) continue;
    const std::string_view trimmed = Trim(line);
    if (trimmed.front() == '#') {
      // A `# x y z ...` comment before the data names the columns (what WriteXyz emits).
      if (!have_columns && cloud.empty()) {
        SplitColumns(trimmed.substr(1), tokens);
        if (tokens.size() >= 3 && Lower(tokens[0]) == "x" && Lower(tokens[1]) == "y" &&
            Lower(tokens[2]) == "z") {
          cols = ColumnsFromNames(tokens, cur);
          have_columns = true;
        }
      }
      continue;
    }
    SplitColumns(trimmed, tokens);
    double probe = 0.0;
    if (cloud.empty() && !plain_header && !tokens.empty() && !ParseDouble(tokens[0], probe)) {
      cols = ColumnsFromNames(tokens, cur);  // a plain header line (CSV)
      have_columns = true;
      plain_header = true;
      continue;
    }
    if (!have_columns) {
      if (tokens.size() < 3)
        cur.FailLine("expected at least 3 columns (x y z), found " + std::to_string(tokens.size()));
      cols = DefaultColumns(tokens.size());
      have_columns = true;
    }
    if (cloud.empty()) {
      for (Column& c : cols)
        if (c.sink == Sink::kExtra) {
          c.extra_index = cloud.extra.size();
          cloud.extra.push_back({c.name, FieldType::kFloat64, 1, {}});  // exact: GPS times need it
        }
    }
    if (tokens.size() != cols.size())
      cur.FailLine("expected " + std::to_string(cols.size()) + " columns, found " +
                   std::to_string(tokens.size()));
    Eigen::Vector3f p = Eigen::Vector3f::Zero();
    Eigen::Vector3f n = Eigen::Vector3f::Zero();
    for (std::size_t i = 0; i < cols.size(); ++i) {
      double v = 0.0;
      if (!ParseDouble(tokens[i], v))
        cur.FailLine("column '" + cols[i].name + "': not a number: '" + std::string(tokens[i]) + "'");
      switch (cols[i].sink) {
        case Sink::kX:
          p.x() = static_cast<float>(v);
          break;
        case Sink::kY:
          p.y() = static_cast<float>(v);
          break;
        case Sink::kZ:
          p.z() = static_cast<float>(v);
          break;
        case Sink::kIntensity:
          cloud.intensity.push_back(static_cast<float>(v));
          break;
        case Sink::kNormalX:
          n.x() = static_cast<float>(v);
          break;
        case Sink::kNormalY:
          n.y() = static_cast<float>(v);
          break;
        case Sink::kNormalZ:
          n.z() = static_cast<float>(v);
          break;
        case Sink::kLabel:
          cloud.labels.push_back(ToUnsigned<std::uint32_t>(v, 4294967295.0, cur, cols[i].name));
          break;
        case Sink::kRgba:
          cloud.rgba.push_back(ToUnsigned<std::uint32_t>(v, 4294967295.0, cur, cols[i].name));
          break;
        case Sink::kRing:
          cloud.ring.push_back(ToUnsigned<std::uint16_t>(v, 65535.0, cur, cols[i].name));
          break;
        case Sink::kTime:
          cloud.time.push_back(static_cast<float>(v));
          break;
        case Sink::kExtra:
          cloud.extra[cols[i].extra_index].values.push_back(v);
          break;
      }
    }
    if (HasSink(cols, Sink::kNormalX) || HasSink(cols, Sink::kNormalY) || HasSink(cols, Sink::kNormalZ))
      cloud.normals.push_back(n);
    cloud.points.push_back(p);
  }
  if (cloud.points.size() > 0xffffffffu) throw FormatError::InFile(name, "more than 2^32-1 points");
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

PointCloud ReadXyz(const std::filesystem::path& path) { return ParseXyz(ReadWholeFile(path), path.string()); }

void WriteXyz(const std::filesystem::path& path, const PointCloud& cloud) {
  cloud.CheckConsistent();
  std::string ext = Lower(path.extension().string());
  const bool csv = ext == ".csv";
  const char sep = csv ? ',' : ' ';
  std::vector<const ExtraField*> extras;
  for (const auto& f : cloud.extra)
    if (f.count == 1) extras.push_back(&f);
  std::vector<std::string> names{"x", "y", "z"};
  if (cloud.HasIntensity()) names.emplace_back("intensity");
  if (cloud.HasNormals()) names.insert(names.end(), {"normal_x", "normal_y", "normal_z"});
  if (cloud.HasLabels()) names.emplace_back("label");
  if (cloud.HasRgba()) names.emplace_back("rgba");
  if (cloud.HasRing()) names.emplace_back("ring");
  if (cloud.HasTime()) names.emplace_back("time");
  for (const ExtraField* f : extras) names.push_back(f->name);

  WriteAtomically(path, [&](std::ostream& out) {
    std::string line = csv ? "" : "# ";
    for (std::size_t i = 0; i < names.size(); ++i) line += (i ? std::string(1, sep) : "") + names[i];
    out << line << '\n';
    char buf[64];
    auto put = [&](auto value, bool first) {
      if (!first) line.push_back(sep);
      if constexpr (std::is_floating_point_v<decltype(value)>) {
        if (std::isnan(value)) {
          line += "nan";
          return;
        }
        if (std::isinf(value)) {
          line += value > 0 ? "inf" : "-inf";
          return;
        }
      }
      const auto res = std::to_chars(buf, buf + sizeof(buf), value);
      line.append(buf, res.ptr);
    };
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      line.clear();
      const Eigen::Vector3f& p = cloud.points[i];
      put(p.x(), true);
      put(p.y(), false);
      put(p.z(), false);
      if (cloud.HasIntensity()) put(cloud.intensity[i], false);
      if (cloud.HasNormals())
        for (int k = 0; k < 3; ++k) put(cloud.normals[i][k], false);
      if (cloud.HasLabels()) put(cloud.labels[i], false);
      if (cloud.HasRgba()) put(cloud.rgba[i], false);
      if (cloud.HasRing()) put(cloud.ring[i], false);
      if (cloud.HasTime()) put(cloud.time[i], false);
      for (const ExtraField* f : extras) put(f->values[i], false);  // shortest exact text of the double
      line.push_back('\n');
      out.write(line.data(), static_cast<std::streamsize>(line.size()));
    }
  });
}

}  // namespace facet::io
