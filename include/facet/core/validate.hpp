#pragma once
/// \file Validation of configuration fields, shared by every module's Validate().
#include <stdexcept>
#include <string>
#include <string_view>

namespace facet {

/// In CONFIG, requires `ok`: throws std::invalid_argument("CONFIG.FIELD = VALUE must be RULE") otherwise.
/// Example: RequireConfig("VoxelConfig", c.voxel_m > 0, "voxel_m", c.voxel_m, "> 0").
inline void RequireConfig(std::string_view config, bool ok, std::string_view field, double value,
                          std::string_view rule) {
  if (ok) return;
  std::string message(config);
  message.append(".")
      .append(field)
      .append(" = ")
      .append(std::to_string(value))
      .append(" must be ")
      .append(rule);
  throw std::invalid_argument(message);
}

}  // namespace facet
