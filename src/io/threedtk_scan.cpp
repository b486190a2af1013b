// 3DTK (slam6d) `.3d` scans: `x y z [reflectance]` per line in centimetres, left-handed frame.
#include <charconv>
#include <cmath>
#include <limits>
#include <ostream>
#include <string>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/threedtk.hpp"

namespace facet::io {
namespace {

/// `W x H` (the optional first line of old .3d files).
bool IsSizeLine(const std::vector<std::string_view>& t) {
  std::int64_t a = 0, b = 0;
  return t.size() == 3 && (t[1] == "x" || t[1] == "X") && detail::ParseInt(t[0], a) &&
         detail::ParseInt(t[2], b);
}

}  // namespace

PointCloud Parse3dtkScan(std::string_view bytes, const std::string& name) {
  detail::TextCursor cur(bytes, name);
  PointCloud cloud;
  std::size_t columns = 0;
  bool first = true;
  while (!cur.AtEnd()) {
    const std::string_view line = cur.NextLine();
    const std::vector<std::string_view> t = detail::SplitWhitespace(line);
    if (t.empty() || t[0].front() == '#') continue;
    if (first) {
      first = false;
      if (IsSizeLine(t)) continue;
    }
    if (columns == 0) {
      if (t.size() != 3 && t.size() != 4)
        cur.FailLine("expected 3 (x y z) or 4 (x y z reflectance) columns, found " +
                     std::to_string(t.size()));
      columns = t.size();
    } else if (t.size() != columns) {
      cur.FailLine("expected " + std::to_string(columns) + " columns, found " + std::to_string(t.size()));
    }
    double v[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < columns; ++i)
      if (!detail::ParseDouble(t[i], v[i])) cur.FailLine("not a number: '" + std::string(t[i]) + "'");
    // x = z_3dtk / 100, y = -x_3dtk / 100, z = y_3dtk / 100 (threedtk.hpp).
    cloud.points.emplace_back(static_cast<float>(v[2] / 100.0), static_cast<float>(-v[0] / 100.0),
                              static_cast<float>(v[1] / 100.0));
    if (columns == 4) cloud.intensity.push_back(static_cast<float>(v[3]));
  }
  if (cloud.points.size() > std::numeric_limits<std::uint32_t>::max())
    throw FormatError::InFile(name, "more than 2^32-1 points");
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  return cloud;
}

PointCloud Read3dtkScan(const std::filesystem::path& path) {
  return Parse3dtkScan(ReadWholeFile(path), path.string());
}

void Write3dtkScan(const std::filesystem::path& path, const PointCloud& cloud) {
  cloud.CheckConsistent();
  WriteAtomically(path, [&cloud](std::ostream& out) {
    std::string line;
    char buf[32];
    auto put = [&](double v) {
      const auto r = std::to_chars(buf, buf + sizeof(buf), v);
      line.append(buf, r.ptr);
    };
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.IsValid(i)) continue;
      const Eigen::Vector3d p = cloud.points[i].cast<double>();
      line.clear();
      put(-p.y() * 100.0);
      line.push_back(' ');
      put(p.z() * 100.0);
      line.push_back(' ');
      put(p.x() * 100.0);
      if (cloud.HasIntensity()) {
        line.push_back(' ');
        put(static_cast<double>(cloud.intensity[i]));
      }
      line.push_back('\n');
      out.write(line.data(), static_cast<std::streamsize>(line.size()));
    }
  });
}

}  // namespace facet::io
