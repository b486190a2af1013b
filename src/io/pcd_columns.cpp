// Scalar type tables and the name → member binding shared by the PCD and PLY readers.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "pcd_columns.hpp"
#include "pcd_scalar.hpp"

namespace facet::io::detail {

std::size_t ScalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kI8:
    case ScalarType::kU8: return 1;
    case ScalarType::kI16:
    case ScalarType::kU16: return 2;
    case ScalarType::kI32:
    case ScalarType::kU32:
    case ScalarType::kF32: return 4;
    case ScalarType::kI64:
    case ScalarType::kU64:
    case ScalarType::kF64: return 8;
  }
  return 0;
}

bool IsFloat(ScalarType type) { return type == ScalarType::kF32 || type == ScalarType::kF64; }

FieldType ToFieldType(ScalarType type) {
  switch (type) {
    case ScalarType::kI8: return FieldType::kInt8;
    case ScalarType::kU8: return FieldType::kUInt8;
    case ScalarType::kI16: return FieldType::kInt16;
    case ScalarType::kU16: return FieldType::kUInt16;
    case ScalarType::kI32: return FieldType::kInt32;
    case ScalarType::kU32: return FieldType::kUInt32;
    case ScalarType::kF32: return FieldType::kFloat32;
    case ScalarType::kI64:
    case ScalarType::kU64:
    case ScalarType::kF64: return FieldType::kFloat64;
  }
  return FieldType::kFloat64;
}

ScalarType FromFieldType(FieldType type) {
  switch (type) {
    case FieldType::kInt8: return ScalarType::kI8;
    case FieldType::kUInt8: return ScalarType::kU8;
    case FieldType::kInt16: return ScalarType::kI16;
    case FieldType::kUInt16: return ScalarType::kU16;
    case FieldType::kInt32: return ScalarType::kI32;
    case FieldType::kUInt32: return ScalarType::kU32;
    case FieldType::kFloat32: return ScalarType::kF32;
    case FieldType::kFloat64: return ScalarType::kF64;
  }
  return ScalarType::kF64;
}

bool PcdScalarType(char letter, std::size_t size, ScalarType& type) {
  static constexpr std::array<ScalarType, 4> kSigned{ScalarType::kI8, ScalarType::kI16, ScalarType::kI32,
                                                     ScalarType::kI64};
  static constexpr std::array<ScalarType, 4> kUnsigned{ScalarType::kU8, ScalarType::kU16, ScalarType::kU32,
                                                       ScalarType::kU64};
  const int slot = size == 1 ? 0 : size == 2 ? 1 : size == 4 ? 2 : size == 8 ? 3 : -1;
  if (slot < 0) return false;
  switch (letter) {
    case 'I': type = kSigned[static_cast<std::size_t>(slot)]; return true;
    case 'U': type = kUnsigned[static_cast<std::size_t>(slot)]; return true;
    case 'F':
      if (size != 4 && size != 8) return false;
      type = size == 4 ? ScalarType::kF32 : ScalarType::kF64;
      return true;
    default: return false;
  }
}

char PcdTypeLetter(ScalarType type) {
  if (IsFloat(type)) return 'F';
  switch (type) {
    case ScalarType::kI8:
    case ScalarType::kI16:
    case ScalarType::kI32:
    case ScalarType::kI64: return 'I';
    default: return 'U';
  }
}

namespace {
struct PlyTypeName {
  const char* name;
  ScalarType type;
};
constexpr std::array<PlyTypeName, 16> kPlyTypes{{
    {"char", ScalarType::kI8},     {"uchar", ScalarType::kU8},    {"short", ScalarType::kI16},
    {"ushort", ScalarType::kU16},  {"int", ScalarType::kI32},     {"uint", ScalarType::kU32},
    {"float", ScalarType::kF32},   {"double", ScalarType::kF64},  {"int8", ScalarType::kI8},
    {"uint8", ScalarType::kU8},    {"int16", ScalarType::kI16},   {"uint16", ScalarType::kU16},
    {"int32", ScalarType::kI32},   {"uint32", ScalarType::kU32},  {"float32", ScalarType::kF32},
    {"float64", ScalarType::kF64},
}};
}  // namespace

bool PlyScalarType(std::string_view name, ScalarType& type) {
  for (const auto& t : kPlyTypes)
    if (name == t.name) {
      type = t.type;
      return true;
    }
  return false;
}

const char* PlyTypeName(ScalarType type) {
  for (const auto& t : kPlyTypes)
    if (t.type == type) return t.name;
  return "double";  // 8-byte integers have no PLY type; writers never ask for them
}

namespace {

Target TargetOf(const Column& c, Naming naming) {
  if (c.count != 1) return Target::kExtra;
  const std::string& n = c.name;
  const bool integer = !IsFloat(c.type);
  if (n == "x") return Target::kX;
  if (n == "y") return Target::kY;
  if (n == "z") return Target::kZ;
  if (n == "normal_x" || (naming == Naming::kPly && n == "nx")) return Target::kNormalX;
  if (n == "normal_y" || (naming == Naming::kPly && n == "ny")) return Target::kNormalY;
  if (n == "normal_z" || (naming == Naming::kPly && n == "nz")) return Target::kNormalZ;
  if (n == "intensity" || (naming == Naming::kPly && n == "scalar_intensity")) return Target::kIntensity;
  if (n == "label" && integer) return Target::kLabel;
  if (naming == Naming::kPcd && ScalarSize(c.type) == 4) {
    if (n == "rgb") return Target::kRgb;
    if (n == "rgba") return Target::kRgba;
  }
  if (naming == Naming::kPly) {
    if (n == "red" || n == "diffuse_red") return Target::kRed;
    if (n == "green" || n == "diffuse_green") return Target::kGreen;
    if (n == "blue" || n == "diffuse_blue") return Target::kBlue;
    if (n == "alpha") return Target::kAlpha;
  }
  if (n == "ring" && integer) return Target::kRing;
  // Only float32 times fill the float member; float64 times (absolute stamps) keep their precision
  // as an extra field, so a write-read round trip maps every field to the same place.
  if ((n == "time" || n == "t") && c.type == ScalarType::kF32) return Target::kTime;
  return Target::kExtra;
}

// Members that several targets share (normals, rgba) are claimed per target.
bool Claim(std::array<bool, 32>& used, Target t) {
  const auto slot = static_cast<std::size_t>(t);
  if (used[slot]) return false;
  if ((t == Target::kRgb && used[static_cast<std::size_t>(Target::kRgba)]) ||
      (t == Target::kRgba && used[static_cast<std::size_t>(Target::kRgb)]))
    return false;
  used[slot] = true;
  return true;
}

}  // namespace

// Names the writers emit for dedicated members. When a file has both such a name and an alias
// of it (rgb and rgba, t and time, scalar_intensity and intensity), the written name wins and
// the alias becomes an extra field, so a written file never holds the same name twice.
bool IsWrittenName(const std::string& n, Naming naming) {
  static constexpr std::array<const char*, 11> kCommon{"x", "y", "z", "intensity", "label", "ring", "time",
                                                       "normal_x", "normal_y", "normal_z", "rgba"};
  static constexpr std::array<const char*, 7> kPly{"nx", "ny", "nz", "red", "green", "blue", "alpha"};
  for (const char* w : kCommon)
    if (n == w) return naming == Naming::kPcd || n.rfind("normal_", 0) != 0;
  if (naming == Naming::kPly)
    for (const char* w : kPly)
      if (n == w) return true;
  return false;
}

void BindColumns(std::vector<Column>& columns, Naming naming, std::size_t n, PointCloud& cloud) {
  std::array<bool, 32> used{};
  for (int pass = 0; pass < 2; ++pass)
    for (Column& c : columns) {
      if (IsWrittenName(c.name, naming) != (pass == 0)) continue;
      Target t = c.name == "_" ? Target::kSkip : TargetOf(c, naming);
      if (t != Target::kExtra && t != Target::kSkip && !Claim(used, t)) t = Target::kExtra;
      c.target = t;
    }
  auto has = [&used](Target t) { return used[static_cast<std::size_t>(t)]; };
  for (Column& c : columns)
    if (c.target == Target::kExtra) {
      c.extra_index = cloud.extra.size();
      cloud.extra.push_back(ExtraField{c.name, ToFieldType(c.type), c.count, std::vector<double>(n * c.count)});
    }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool xyz = has(Target::kX) && has(Target::kY) && has(Target::kZ);
  cloud.points.assign(n, xyz ? Eigen::Vector3f::Zero() : Eigen::Vector3f(nan, nan, nan));
  if (has(Target::kNormalX) || has(Target::kNormalY) || has(Target::kNormalZ))
    cloud.normals.assign(n, Eigen::Vector3f(nan, nan, nan));
  if (has(Target::kIntensity)) cloud.intensity.assign(n, 0.0f);
  if (has(Target::kLabel)) cloud.labels.assign(n, 0u);
  if (has(Target::kRing)) cloud.ring.assign(n, std::uint16_t{0});
  if (has(Target::kTime)) cloud.time.assign(n, 0.0f);
  // Packed columns (PCD) overwrite the word; channels (PLY) OR their byte into opaque black.
  if (has(Target::kRgb) || has(Target::kRgba)) cloud.rgba.assign(n, 0u);
  else if (has(Target::kRed) || has(Target::kGreen) || has(Target::kBlue) || has(Target::kAlpha))
    cloud.rgba.assign(n, has(Target::kAlpha) ? 0u : 0xFF000000u);
}

void MakeNamesUnique(std::vector<std::string>& names) {
  std::unordered_set<std::string> taken(names.begin(), names.end());
  std::unordered_set<std::string> used;
  for (std::string& n : names) {
    if (used.insert(n).second) continue;
    std::string candidate;
    for (int k = 1; candidate.empty() || taken.count(candidate) != 0; ++k) candidate = n + "_" + std::to_string(k);
    taken.insert(candidate);
    used.insert(candidate);
    n = candidate;
  }
}

double LoadAsDouble(ScalarType type, const char* p, bool big_endian) {
  double out = 0.0;
  WithScalarType(type, [&](auto tag) {
    using T = decltype(tag);
    out = static_cast<double>(big_endian ? LoadScalar<T, true>(p) : LoadScalar<T, false>(p));
  });
  return out;
}

std::int64_t LoadAsInt64(ScalarType type, const char* p, bool big_endian) {
  std::int64_t out = 0;
  WithScalarType(type, [&](auto tag) {
    using T = decltype(tag);
    const T v = big_endian ? LoadScalar<T, true>(p) : LoadScalar<T, false>(p);
    if constexpr (std::is_floating_point_v<T>) {
      out = SaturateCast<std::int64_t>(static_cast<double>(v));
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      out = v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                ? std::numeric_limits<std::int64_t>::max()
                : static_cast<std::int64_t>(v);
    } else {
      out = static_cast<std::int64_t>(v);
    }
  });
  return out;
}

bool ParseScalarToken(ScalarType type, std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = first + token.size();
  if (type == ScalarType::kF32) {
    float f = 0.0f;
    const auto [ptr, ec] = std::from_chars(first, last, f);
    if (ec != std::errc() || ptr != last) return false;
    value = f;
    return true;
  }
  double d = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, d);
  if (ec != std::errc() || ptr != last) return false;
  if (type == ScalarType::kF64) {
    value = d;
    return true;
  }
  // Integers: exact digits or an integral decimal ("3", "3.0", "3e2"), inside the type's range.
  bool ok = false;
  WithScalarType(type, [&](auto tag) {
    using T = decltype(tag);
    ok = std::isfinite(d) && d == std::floor(d) && d >= static_cast<double>(std::numeric_limits<T>::min()) &&
         d <= static_cast<double>(std::numeric_limits<T>::max());
  });
  value = d;
  return ok;
}

void AppendDouble(double v, std::string& out) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, ec == std::errc() ? ptr : buf);
}

}  // namespace facet::io::detail
