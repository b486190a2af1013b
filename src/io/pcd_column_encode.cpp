// PointCloud members → file scalars, one column per call (the mirror of pcd_column_decode.cpp).
#include <bit>
#include <charconv>
#include <cmath>

#include "pcd_columns.hpp"
#include "pcd_scalar.hpp"

namespace facet::io::detail {
namespace {

struct Source {
  const PointCloud& cloud;
  const double* extra;  // values of the extra field, or nullptr
  std::uint32_t count;
  std::uint32_t k;
};

// The value of point i as the member stores it (float, uint32, uint16 or double).
template <Target kTarget>
inline auto Get(const Source& s, std::size_t i) {
  if constexpr (kTarget == Target::kX) return s.cloud.points[i].x();
  if constexpr (kTarget == Target::kY) return s.cloud.points[i].y();
  if constexpr (kTarget == Target::kZ) return s.cloud.points[i].z();
  if constexpr (kTarget == Target::kNormalX) return s.cloud.normals[i].x();
  if constexpr (kTarget == Target::kNormalY) return s.cloud.normals[i].y();
  if constexpr (kTarget == Target::kNormalZ) return s.cloud.normals[i].z();
  if constexpr (kTarget == Target::kIntensity) return s.cloud.intensity[i];
  if constexpr (kTarget == Target::kTime) return s.cloud.time[i];
  if constexpr (kTarget == Target::kLabel) return s.cloud.labels[i];
  if constexpr (kTarget == Target::kRing) return s.cloud.ring[i];
  if constexpr (kTarget == Target::kRgb) return s.cloud.rgba[i] & 0x00FFFFFFu;
  if constexpr (kTarget == Target::kRgba) return s.cloud.rgba[i];
  if constexpr (kTarget == Target::kRed) return static_cast<std::uint8_t>(s.cloud.rgba[i] >> 16);
  if constexpr (kTarget == Target::kGreen) return static_cast<std::uint8_t>(s.cloud.rgba[i] >> 8);
  if constexpr (kTarget == Target::kBlue) return static_cast<std::uint8_t>(s.cloud.rgba[i]);
  if constexpr (kTarget == Target::kAlpha) return static_cast<std::uint8_t>(s.cloud.rgba[i] >> 24);
  if constexpr (kTarget == Target::kExtra) return s.extra[i * s.count + s.k];
  if constexpr (kTarget == Target::kSkip) return std::uint8_t{0};
}

// Member value → file type T. Packed colour keeps its bits; everything else converts by value.
template <Target kTarget, typename T, typename V>
inline T Convert(V v) {
  if constexpr ((kTarget == Target::kRgb || kTarget == Target::kRgba) && sizeof(T) == 4) {
    return std::bit_cast<T>(static_cast<std::uint32_t>(v));
  } else if constexpr (std::is_floating_point_v<T> || std::is_floating_point_v<V>) {
    return SaturateCast<T>(static_cast<double>(v));
  } else {
    return static_cast<T>(v);
  }
}

template <Target kTarget, typename T, bool kSwap>
void Loop(const Source& s, char* base, std::size_t stride, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) StoreScalar<T, kSwap>(base + i * stride, Convert<kTarget, T>(Get<kTarget>(s, i)));
}

template <Target kTarget>
void Typed(const Source& s, ScalarType type, char* base, std::size_t stride, std::size_t n, bool swap) {
  WithScalarType(type, [&](auto tag) {
    using T = decltype(tag);
    if (swap)
      Loop<kTarget, T, true>(s, base, stride, n);
    else
      Loop<kTarget, T, false>(s, base, stride, n);
  });
}

template <Target kTarget>
void TypedToken(const Source& s, ScalarType type, std::size_t i, std::string& out) {
  WithScalarType(type, [&](auto tag) {
    using T = decltype(tag);
    const T v = Convert<kTarget, T>(Get<kTarget>(s, i));
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(v)) {
        out += "nan";
        return;
      }
    }
    char buf[40];
    const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
    out.append(buf, ec == std::errc() ? ptr : buf);
  });
}


Source MakeSource(const Column& column, std::uint32_t k, const PointCloud& cloud) {
  const double* extra = column.target == Target::kExtra ? cloud.extra[column.extra_index].values.data() : nullptr;
  return Source{cloud, extra, column.count, k};
}

}  // namespace

void EncodeColumn(const Column& column, std::uint32_t k, const PointCloud& cloud, char* base, std::size_t stride,
                  bool big_endian) {
  const Source source = MakeSource(column, k, cloud);
  WithTarget(column.target, [&](auto target) {
    Typed<decltype(target)::value>(source, column.type, base, stride, cloud.size(), big_endian);
  });
}

void EncodeToken(const Column& column, std::uint32_t k, std::size_t i, const PointCloud& cloud, std::string& out) {
  const Source source = MakeSource(column, k, cloud);
  WithTarget(column.target, [&](auto target) { TypedToken<decltype(target)::value>(source, column.type, i, out); });
}

}  // namespace facet::io::detail
