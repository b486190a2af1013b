// PCD writers: header from the cloud's fields, then ascii, binary or binary_compressed payload.
#include <cctype>
#include <algorithm>
#include <lzf.h>

#include <cstring>
#include <limits>
#include <stdexcept>

#include "facet/io/atomic_file.hpp"
#include "facet/io/pcd.hpp"
#include "pcd_columns.hpp"

namespace facet::io {
namespace {

using detail::Column;
using detail::ScalarType;
using detail::Target;

std::vector<Column> OutputColumns(const PointCloud& cloud) {
  std::vector<Column> cols;
  const auto add = [&cols](const char* name, ScalarType type, Target target) { AddOutputColumn(cols, name, type, target); };
  add("x", ScalarType::kF32, Target::kX);
  add("y", ScalarType::kF32, Target::kY);
  add("z", ScalarType::kF32, Target::kZ);
  if (cloud.HasIntensity()) add("intensity", ScalarType::kF32, Target::kIntensity);
  if (cloud.HasNormals()) {
    add("normal_x", ScalarType::kF32, Target::kNormalX);
    add("normal_y", ScalarType::kF32, Target::kNormalY);
    add("normal_z", ScalarType::kF32, Target::kNormalZ);
  }
  if (cloud.HasLabels()) add("label", ScalarType::kU32, Target::kLabel);
  if (cloud.HasRgba()) add("rgba", ScalarType::kU32, Target::kRgba);
  if (cloud.HasRing()) add("ring", ScalarType::kU16, Target::kRing);
  if (cloud.HasTime()) add("time", ScalarType::kF32, Target::kTime);
  for (std::size_t e = 0; e < cloud.extra.size(); ++e) {
    const ExtraField& f = cloud.extra[e];
    // The reader accepts printable names only, so the writer refuses what it could not read back.
    if (f.name.empty() || !std::all_of(f.name.begin(), f.name.end(),
                                       [](char ch) { return std::isgraph(static_cast<unsigned char>(ch)) != 0; }))
      throw std::invalid_argument("EncodePcd: extra field name '" + f.name +
                                  "' is empty or has whitespace or a non-printable character");
    Column c;
    c.name = f.name;
    c.type = detail::FromFieldType(f.type);
    c.count = f.count;
    c.target = Target::kExtra;
    c.extra_index = e;
    cols.push_back(std::move(c));
  }
  std::vector<std::string> names;
  for (const Column& c : cols) names.push_back(c.name);
  detail::MakeNamesUnique(names);
  std::size_t offset = 0;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    Column& c = cols[i];
    c.name = names[i];
    c.offset = offset;
    offset += detail::ScalarSize(c.type) * c.count;
  }
  return cols;
}

std::string Header(const PointCloud& cloud, const std::vector<Column>& cols, PcdEncoding encoding) {
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  auto item = [&h](std::string_view v) {
    h.push_back(' ');
    h.append(v);
  };
  for (const Column& c : cols) item(c.name);
  h.append("\nSIZE");
  for (const Column& c : cols) item(std::to_string(detail::ScalarSize(c.type)));
  h.append("\nTYPE");
  for (const Column& c : cols) item(std::string(1, detail::PcdTypeLetter(c.type)));
  h.append("\nCOUNT");
  for (const Column& c : cols) item(std::to_string(c.count));
  h.append("\nWIDTH ");
  h.append(std::to_string(cloud.width));
  h.append("\nHEIGHT ");
  h.append(std::to_string(cloud.height));
  h.append("\nVIEWPOINT");
  const Pose3& pose = cloud.sensor_pose;
  const double vp[7] = {pose.translation.x(), pose.translation.y(), pose.translation.z(), pose.rotation.w(),
                        pose.rotation.x(),    pose.rotation.y(),    pose.rotation.z()};
  for (double v : vp) {
    h += ' ';
    detail::AppendDouble(v, h);
  }
  h.append("\nPOINTS ");
  h.append(std::to_string(cloud.size()));
  h.append("\nDATA ");
  h += encoding == PcdEncoding::kAscii ? "ascii\n" : encoding == PcdEncoding::kBinary ? "binary\n" : "binary_compressed\n";
  return h;
}

// LZF stream of literal runs only (valid input for lzf_decompress); used if compression would grow.
std::string LiteralLzf(const char* data, std::size_t size) {
  std::string out;
  out.reserve(size + size / 32 + 1);
  for (std::size_t i = 0; i < size; i += 32) {
    const std::size_t run = std::min<std::size_t>(32, size - i);
    out.push_back(static_cast<char>(run - 1));
    out.append(data + i, run);
  }
  return out;
}

void AppendU32(std::string& out, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

}  // namespace

std::string EncodePcd(const PointCloud& cloud, PcdEncoding encoding) {
  cloud.CheckConsistent();
  const std::vector<Column> cols = OutputColumns(cloud);
  const std::size_t n = cloud.size();
  const std::size_t point_size = cols.back().offset + detail::ScalarSize(cols.back().type) * cols.back().count;
  std::string out = Header(cloud, cols, encoding);
  if (encoding == PcdEncoding::kAscii) {
    out.reserve(out.size() + n * point_size * 3);
    for (std::size_t i = 0; i < n; ++i) {
      bool first = true;
      for (const Column& c : cols)
        for (std::uint32_t k = 0; k < c.count; ++k) {
          if (!first) out += ' ';
          first = false;
          detail::EncodeToken(c, k, i, cloud, out);
        }
      out += '\n';
    }
    return out;
  }
  const std::size_t payload = n * point_size;
  if (encoding == PcdEncoding::kBinary) {
    const std::size_t start = out.size();
    out.resize(start + payload);
    for (const Column& c : cols)
      for (std::uint32_t k = 0; k < c.count; ++k)
        detail::EncodeColumn(c, k, cloud, out.data() + start + c.offset + k * detail::ScalarSize(c.type), point_size,
                             false);
    return out;
  }
  if (payload > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("EncodePcd: " + std::to_string(payload) +
                                " payload bytes exceed what binary_compressed can describe (2^32-1)");
  std::string fields(payload, '\0');  // field-major
  for (const Column& c : cols) {
    const std::size_t elem = detail::ScalarSize(c.type);
    for (std::uint32_t k = 0; k < c.count; ++k)
      detail::EncodeColumn(c, k, cloud, fields.data() + n * c.offset + k * elem, elem * c.count, false);
  }
  std::string packed(payload + payload / 16 + 64, '\0');
  const unsigned got = payload == 0 ? 0u
                                    : lzf_compress(fields.data(), static_cast<unsigned>(payload), packed.data(),
                                                   static_cast<unsigned>(std::min<std::size_t>(packed.size(), std::numeric_limits<unsigned>::max())));
  if (got == 0 && payload > 0)
    packed = LiteralLzf(fields.data(), payload);
  else
    packed.resize(got);
  AppendU32(out, static_cast<std::uint32_t>(packed.size()));
  AppendU32(out, static_cast<std::uint32_t>(payload));
  out += packed;
  return out;
}

void WritePcd(const std::filesystem::path& path, const PointCloud& cloud, PcdEncoding encoding) {
  WriteFileAtomically(path, EncodePcd(cloud, encoding));
}

}  // namespace facet::io
