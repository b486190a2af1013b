#pragma once
// Internal to the PCD and PLY codecs: a "column" is one named scalar field of a point record as a
// file stores it (element type, count, byte offset), bound to the PointCloud member it fills.
// Binary payloads are converted one column at a time by tight typed loops (no per-value
// dispatch); text payloads go one token at a time.
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <string_view>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::io::detail {

/// Element type as a file stores it (PCD TYPE/SIZE, PLY property type); wider than FieldType
/// because PCD also allows 8-byte integers.
enum class ScalarType : std::uint8_t { kI8, kU8, kI16, kU16, kI32, kU32, kI64, kU64, kF32, kF64 };

std::size_t ScalarSize(ScalarType type);
bool IsFloat(ScalarType type);
/// The FieldType an extra field of this scalar type gets (8-byte integers become kFloat64).
FieldType ToFieldType(ScalarType type);
ScalarType FromFieldType(FieldType type);
/// PCD TYPE letter and SIZE ("F", 4 → kF32); false when the combination is not valid.
bool PcdScalarType(char letter, std::size_t size, ScalarType& type);
char PcdTypeLetter(ScalarType type);
/// PLY property type names (char uchar ... double and int8 ... float64); false when unknown.
bool PlyScalarType(std::string_view name, ScalarType& type);
const char* PlyTypeName(ScalarType type);

/// Which member of the cloud a column fills.
enum class Target : std::uint8_t {
  kSkip, kX, kY, kZ, kNormalX, kNormalY, kNormalZ, kIntensity, kLabel,
  kRgb,   ///< packed 0x00RRGGBB bits (PCD "rgb"); alpha becomes 255
  kRgba,  ///< packed 0xAARRGGBB bits
  kRed, kGreen, kBlue, kAlpha,  ///< one 8-bit channel of rgba (PLY)
  kRing, kTime, kExtra
};

/// Calls f(std::integral_constant<Target, t>{}) for the runtime target t (kSkip included), so that
/// the column codecs can dispatch to code specialised per target.
template <typename F>
void WithTarget(Target t, F&& f) {
  switch (t) {
    case Target::kSkip: f(std::integral_constant<Target, Target::kSkip>{}); return;
    case Target::kX: f(std::integral_constant<Target, Target::kX>{}); return;
    case Target::kY: f(std::integral_constant<Target, Target::kY>{}); return;
    case Target::kZ: f(std::integral_constant<Target, Target::kZ>{}); return;
    case Target::kNormalX: f(std::integral_constant<Target, Target::kNormalX>{}); return;
    case Target::kNormalY: f(std::integral_constant<Target, Target::kNormalY>{}); return;
    case Target::kNormalZ: f(std::integral_constant<Target, Target::kNormalZ>{}); return;
    case Target::kIntensity: f(std::integral_constant<Target, Target::kIntensity>{}); return;
    case Target::kLabel: f(std::integral_constant<Target, Target::kLabel>{}); return;
    case Target::kRgb: f(std::integral_constant<Target, Target::kRgb>{}); return;
    case Target::kRgba: f(std::integral_constant<Target, Target::kRgba>{}); return;
    case Target::kRed: f(std::integral_constant<Target, Target::kRed>{}); return;
    case Target::kGreen: f(std::integral_constant<Target, Target::kGreen>{}); return;
    case Target::kBlue: f(std::integral_constant<Target, Target::kBlue>{}); return;
    case Target::kAlpha: f(std::integral_constant<Target, Target::kAlpha>{}); return;
    case Target::kRing: f(std::integral_constant<Target, Target::kRing>{}); return;
    case Target::kTime: f(std::integral_constant<Target, Target::kTime>{}); return;
    case Target::kExtra: f(std::integral_constant<Target, Target::kExtra>{}); return;
  }
}

struct Column {
  std::string name;
  ScalarType type = ScalarType::kF32;
  std::uint32_t count = 1;
  std::size_t offset = 0;  ///< byte offset inside a point-major record
  Target target = Target::kSkip;
  std::size_t extra_index = 0;  ///< index into PointCloud::extra for Target::kExtra
};

/// Appends a writer's column: `name`, one element of `type`, filled from `target`.
inline void AddOutputColumn(std::vector<Column>& columns, const char* name, ScalarType type, Target target) {
  Column c;
  c.name = name;
  c.type = type;
  c.target = target;
  columns.push_back(std::move(c));
}

enum class Naming { kPcd, kPly };

/// Chooses each column's target from its name (see pcd.hpp / ply.hpp for the mapping; a
/// second column for an already filled member becomes an extra field) and sizes the cloud's
/// members for `n` points. Callers check first that the payload can hold `n` points.
void BindColumns(std::vector<Column>& columns, Naming naming, std::size_t n, PointCloud& cloud);

/// Converts element `k` of `column` for points 0..n-1, found at base + i * stride.
void DecodeColumn(const Column& column, std::uint32_t k, const char* base, std::size_t stride, std::size_t n,
                  bool big_endian, PointCloud& cloud);
/// Parses one text token as element `k` of `column` for point i; false when the token is not a
/// number of the column's type (or out of its range).
bool DecodeToken(const Column& column, std::uint32_t k, std::size_t i, std::string_view token, PointCloud& cloud);
/// Stores one already-loaded value (exact in a double for the column's type) into point i.
void StoreValue(const Column& column, std::uint32_t k, std::size_t i, double value, PointCloud& cloud);

/// Writes element `k` of `column` for points 0..n-1 to base + i * stride.
void EncodeColumn(const Column& column, std::uint32_t k, const PointCloud& cloud, char* base, std::size_t stride,
                  bool big_endian);
/// Appends element `k` of `column` for point i as text (shortest round-trip form, "nan").
void EncodeToken(const Column& column, std::uint32_t k, std::size_t i, const PointCloud& cloud, std::string& out);

/// Appends "_1", "_2", ... to names already used earlier in the list, so that a written file
/// never declares a field twice (an extra field may carry the name of a dedicated one).
void MakeNamesUnique(std::vector<std::string>& names);

/// Loads one scalar of the given type (for PLY lists and face properties).
double LoadAsDouble(ScalarType type, const char* p, bool big_endian);
/// Loads an integer scalar; values beyond the int64 range saturate. Floats are truncated.
std::int64_t LoadAsInt64(ScalarType type, const char* p, bool big_endian);
/// Parses a token of the given type; false on junk or a value outside the type's range.
bool ParseScalarToken(ScalarType type, std::string_view token, double& value);
/// Shortest round-trip text of a double ("nan" for NaN).
void AppendDouble(double v, std::string& out);

}  // namespace facet::io::detail
