#pragma once
/// \file Degree / radian conversion constants shared by every module.
#include <numbers>

namespace facet {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;  ///< multiply degrees by this for radians
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;  ///< multiply radians by this for degrees

}  // namespace facet
