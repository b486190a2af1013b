#pragma once
/// \file The three terrain classes of seed 002 §3.2 and maps from a data set's label ids to them.
///
/// A label-map file has one `source_id class_name` per line (class_name: vegetation, surface or
/// linear); `#` starts a comment; blank lines are skipped. Ids not listed are ignored (class 0).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "facet/core/point_cloud.hpp"

namespace facet::classify {

/// Class ids written to the `class` field: 0 = none / unclassified.
enum class TerrainClass : std::uint32_t { kNone = 0, kVegetation = 1, kSurface = 2, kLinear = 3 };
inline constexpr std::uint32_t kClassCount = 3;
/// "vegetation", "surface", "linear", "none".
std::string ClassName(std::uint32_t class_id);
/// The id of a class name, 0 when unknown.
std::uint32_t ClassIdOf(std::string_view name);

struct LabelMap {
  std::unordered_map<std::uint32_t, std::uint32_t> to_class;  ///< source id → class id (1..3)
  /// Class of a source id: 0 when unlisted.
  std::uint32_t operator()(std::uint32_t source_id) const;
};

/// Throws facet::FormatError naming `name` and the line (bad id, unknown class, duplicate id,
/// extra columns, an empty map).
LabelMap ParseLabelMap(std::string_view text, const std::string& name);
/// Throws facet::IoError when the file cannot be read.
LabelMap ReadLabelMap(const std::filesystem::path& path);

/// The identity map of labels that already are class ids (1, 2, 3).
LabelMap IdentityLabelMap();
/// The per-point integer field `field` of a cloud ("label" or an integer extra field such as
/// "class"); negative values become 0. Throws std::invalid_argument naming the field and
/// listing the cloud's fields when it is absent or not an integer field.
std::vector<std::uint32_t> IntegerField(const PointCloud& cloud, const std::string& field);

/// Maps every label with `map` (unlisted ids become 0).
std::vector<std::uint32_t> MapLabels(const std::vector<std::uint32_t>& labels, const LabelMap& map);

}  // namespace facet::classify
