// File scalars → PointCloud members, one column per call. The target member and the scalar type
// are resolved once per column, so the per-point loop is a plain typed copy.
#include <bit>
#include <cmath>

#include "pcd_columns.hpp"
#include "pcd_scalar.hpp"

namespace facet::io::detail {
namespace {

template <typename T>
inline std::uint32_t Channel(T v) {
  if constexpr (std::is_floating_point_v<T>) {
    // Floating-point colours are 0..1.
    const double scaled = std::round(static_cast<double>(v) * 255.0);
    return SaturateCast<std::uint8_t>(scaled);
  } else {
    const auto wide = static_cast<std::int64_t>(v);
    return wide < 0 ? 0u : (wide > 255 ? 255u : static_cast<std::uint32_t>(wide));
  }
}

template <typename T>
inline std::uint32_t PackedBits(T v) {
  if constexpr (sizeof(T) == 4) {
    return std::bit_cast<std::uint32_t>(v);
  } else {
    return 0u;  // BindColumns only binds 4-byte columns to packed colour
  }
}

template <typename T>
inline std::uint32_t ToUint32(T v) {
  if constexpr (std::is_floating_point_v<T>) {
    return SaturateCast<std::uint32_t>(static_cast<double>(v));
  } else {
    return static_cast<std::uint32_t>(v);  // modular, like a C cast of the stored integer
  }
}

struct Sink {
  PointCloud& cloud;
  double* extra;  // values of the extra field, or nullptr
  std::uint32_t count;
  std::uint32_t k;
};

template <Target kTarget, typename T>
inline void Put(const Sink& s, std::size_t i, T v) {
  if constexpr (kTarget == Target::kX) s.cloud.points[i].x() = static_cast<float>(v);
  if constexpr (kTarget == Target::kY) s.cloud.points[i].y() = static_cast<float>(v);
  if constexpr (kTarget == Target::kZ) s.cloud.points[i].z() = static_cast<float>(v);
  if constexpr (kTarget == Target::kNormalX) s.cloud.normals[i].x() = static_cast<float>(v);
  if constexpr (kTarget == Target::kNormalY) s.cloud.normals[i].y() = static_cast<float>(v);
  if constexpr (kTarget == Target::kNormalZ) s.cloud.normals[i].z() = static_cast<float>(v);
  if constexpr (kTarget == Target::kIntensity) s.cloud.intensity[i] = static_cast<float>(v);
  if constexpr (kTarget == Target::kTime) s.cloud.time[i] = static_cast<float>(v);
  if constexpr (kTarget == Target::kLabel) s.cloud.labels[i] = ToUint32(v);
  if constexpr (kTarget == Target::kRing) s.cloud.ring[i] = static_cast<std::uint16_t>(ToUint32(v));
  if constexpr (kTarget == Target::kRgb) s.cloud.rgba[i] = 0xFF000000u | (PackedBits(v) & 0x00FFFFFFu);
  if constexpr (kTarget == Target::kRgba) s.cloud.rgba[i] = PackedBits(v);
  if constexpr (kTarget == Target::kRed) s.cloud.rgba[i] |= Channel(v) << 16;
  if constexpr (kTarget == Target::kGreen) s.cloud.rgba[i] |= Channel(v) << 8;
  if constexpr (kTarget == Target::kBlue) s.cloud.rgba[i] |= Channel(v);
  if constexpr (kTarget == Target::kAlpha) s.cloud.rgba[i] |= Channel(v) << 24;
  if constexpr (kTarget == Target::kExtra) s.extra[i * s.count + s.k] = static_cast<double>(v);
}

template <Target kTarget, typename T, bool kSwap>
void Loop(const Sink& s, const char* base, std::size_t stride, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) Put<kTarget>(s, i, LoadScalar<T, kSwap>(base + i * stride));
}

template <Target kTarget>
void Typed(const Sink& s, ScalarType type, const char* base, std::size_t stride, std::size_t n, bool swap) {
  WithScalarType(type, [&](auto tag) {
    using T = decltype(tag);
    if (swap)
      Loop<kTarget, T, true>(s, base, stride, n);
    else
      Loop<kTarget, T, false>(s, base, stride, n);
  });
}

template <Target kTarget>
void TypedToken(const Sink& s, ScalarType type, std::size_t i, double value) {
  WithScalarType(type, [&](auto tag) {
    using T = decltype(tag);
    Put<kTarget>(s, i, SaturateCast<T>(value));
  });
}


Sink MakeSink(const Column& column, std::uint32_t k, PointCloud& cloud) {
  double* extra = column.target == Target::kExtra ? cloud.extra[column.extra_index].values.data() : nullptr;
  return Sink{cloud, extra, column.count, k};
}

}  // namespace

void DecodeColumn(const Column& column, std::uint32_t k, const char* base, std::size_t stride, std::size_t n,
                  bool big_endian, PointCloud& cloud) {
  const Sink sink = MakeSink(column, k, cloud);
  WithTarget(column.target, [&](auto target) {
    if constexpr (decltype(target)::value != Target::kSkip) Typed<decltype(target)::value>(sink, column.type, base, stride, n, big_endian); });
}

void StoreValue(const Column& column, std::uint32_t k, std::size_t i, double value, PointCloud& cloud) {
  const Sink sink = MakeSink(column, k, cloud);
  WithTarget(column.target, [&](auto target) {
    if constexpr (decltype(target)::value != Target::kSkip) TypedToken<decltype(target)::value>(sink, column.type, i, value); });
}

bool DecodeToken(const Column& column, std::uint32_t k, std::size_t i, std::string_view token, PointCloud& cloud) {
  double value = 0.0;
  if (!ParseScalarToken(column.type, token, value)) return false;
  const Sink sink = MakeSink(column, k, cloud);
  WithTarget(column.target, [&](auto target) {
    if constexpr (decltype(target)::value != Target::kSkip) TypedToken<decltype(target)::value>(sink, column.type, i, value); });
  return true;
}

}  // namespace facet::io::detail
