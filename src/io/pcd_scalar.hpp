#pragma once
// Internal: typed loads and stores of file scalars (either byte order) and the dispatch from a
// runtime ScalarType to a compile-time C++ type.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "pcd_columns.hpp"

namespace facet::io::detail {

template <typename T>
inline T ByteSwapped(T v) {
  if constexpr (sizeof(T) == 1) {
    return v;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, &v, sizeof(T));
    if constexpr (sizeof(T) == 2) u = static_cast<U>(__builtin_bswap16(u));
    if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    std::memcpy(&v, &u, sizeof(T));
    return v;
  }
}

template <typename T, bool kSwap>
inline T LoadScalar(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if constexpr (kSwap) v = ByteSwapped(v);
  return v;
}

template <typename T, bool kSwap>
inline void StoreScalar(char* p, T v) {
  if constexpr (kSwap) v = ByteSwapped(v);
  std::memcpy(p, &v, sizeof(T));
}

/// Converts a double to T without undefined behaviour: NaN becomes 0 for integer types, values
/// beyond T's range saturate.
template <typename T>
inline T SaturateCast(double v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else {
    if (std::isnan(v)) return T{0};
    // 2^digits (exact as a double): anything at or above it does not fit.
    constexpr double kMax = static_cast<double>(std::numeric_limits<T>::max());
    constexpr double kUpper = std::numeric_limits<T>::digits < 53 ? kMax + 1.0 : kMax;
    constexpr double kLower = static_cast<double>(std::numeric_limits<T>::min());
    if (v >= kUpper) return std::numeric_limits<T>::max();
    if (v <= kLower) return std::numeric_limits<T>::min();
    return static_cast<T>(v);
  }
}

/// Calls f(T{}) with T the C++ type of `type`.
template <typename F>
inline void WithScalarType(ScalarType type, F&& f) {
  switch (type) {
    case ScalarType::kI8: f(std::int8_t{}); return;
    case ScalarType::kU8: f(std::uint8_t{}); return;
    case ScalarType::kI16: f(std::int16_t{}); return;
    case ScalarType::kU16: f(std::uint16_t{}); return;
    case ScalarType::kI32: f(std::int32_t{}); return;
    case ScalarType::kU32: f(std::uint32_t{}); return;
    case ScalarType::kI64: f(std::int64_t{}); return;
    case ScalarType::kU64: f(std::uint64_t{}); return;
    case ScalarType::kF32: f(float{}); return;
    case ScalarType::kF64: f(double{}); return;
  }
}

}  // namespace facet::io::detail
