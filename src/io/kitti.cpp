// KITTI velodyne .bin: headerless little-endian float32 records x y z reflectance.
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "detail/text_cursor.hpp"
#include "facet/core/error.hpp"
#include "facet/io/atomic_file.hpp"
#include "facet/io/text_formats.hpp"

namespace facet::io {
namespace {

constexpr std::size_t kRecordBytes = 16;

std::size_t CheckedRecordCount(std::string_view bytes, const std::string& name) {
  const std::size_t tail = bytes.size() % kRecordBytes;
  if (tail != 0)
    throw FormatError::AtByte(
        name, bytes.size() - tail,
        "trailing partial record of " + std::to_string(tail) + " bytes (records are 16 bytes)");
  const std::size_t n = bytes.size() / kRecordBytes;
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw FormatError::InFile(name, "more than 2^32-1 points");
  return n;
}

}  // namespace

PointCloud ParseKittiBin(std::string_view bytes, const std::string& name) {
  const std::size_t n = CheckedRecordCount(bytes, name);
  PointCloud cloud = PointCloud::Unorganized(n);
  cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* rec = bytes.data() + i * kRecordBytes;
    cloud.points[i] = {detail::LoadLE<float>(rec), detail::LoadLE<float>(rec + 4),
                       detail::LoadLE<float>(rec + 8)};
    cloud.intensity[i] = detail::LoadLE<float>(rec + 12);
  }
  return cloud;
}

PointCloud ReadKittiBin(const std::filesystem::path& path) {
  return ParseKittiBin(ReadWholeFile(path), path.string());
}

PointCloud ParseKittiBinOrganized(std::string_view bytes, const std::string& name, std::uint32_t rings) {
  if (rings == 0 || rings > 65535)
    throw std::invalid_argument("ParseKittiBinOrganized: rings = " + std::to_string(rings) +
                                ", needs 1..65535");
  const std::size_t n = CheckedRecordCount(bytes, name);
  if (n == 0) throw FormatError::InFile(name, "no records for an organized scan");
  if (n % rings != 0)
    throw FormatError::InFile(
        name, std::to_string(n) + " records are not a multiple of " + std::to_string(rings) + " rings");
  const auto cols = static_cast<std::uint32_t>(n / rings);
  PointCloud cloud = PointCloud::Organized(cols, rings);
  cloud.intensity.assign(n, 0.0f);
  cloud.ring.resize(n);
  for (std::uint32_t c = 0; c < cols; ++c) {
    for (std::uint32_t r = 0; r < rings; ++r) {
      const char* rec = bytes.data() + (static_cast<std::size_t>(c) * rings + r) * kRecordBytes;
      const Eigen::Vector3f p(detail::LoadLE<float>(rec), detail::LoadLE<float>(rec + 4),
                              detail::LoadLE<float>(rec + 8));
      const std::size_t out = cloud.Index(c, r);
      if (!(p.x() == 0.0f && p.y() == 0.0f && p.z() == 0.0f)) cloud.points[out] = p;  // (0,0,0) = no return
      cloud.intensity[out] = detail::LoadLE<float>(rec + 12);
      cloud.ring[out] = static_cast<std::uint16_t>(r);
    }
  }
  return cloud;
}

PointCloud ReadKittiBinOrganized(const std::filesystem::path& path, std::uint32_t rings) {
  return ParseKittiBinOrganized(ReadWholeFile(path), path.string(), rings);
}

void WriteKittiBin(const std::filesystem::path& path, const PointCloud& cloud) {
  cloud.CheckConsistent();
  WriteAtomically(path, [&cloud](std::ostream& out) {
    std::string buf;
    buf.reserve(cloud.size() * kRecordBytes);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.IsValid(i)) continue;
      const float rec[4] = {cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z(),
                            cloud.HasIntensity() ? cloud.intensity[i] : 0.0f};
      buf.append(reinterpret_cast<const char*>(rec), sizeof(rec));
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

}  // namespace facet::io
