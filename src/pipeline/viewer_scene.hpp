#pragma once
// The scene that report.html's viewer draws, as JSON (typed arrays as base64).
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "run_context.hpp"

namespace facet::pipeline::detail {

/// Standard base64 (RFC 4648, with padding).
std::string Base64(std::string_view bytes);

/// {"points":{"count","size_m","xyz","fields":{"plane","truth"}},"mesh":{"triangles","positions",
///  "indices","triangle_plane"},"trajectories":[{"name","colour","xyz"}],"legend":{mode:[{"id",
///  "name","colour","count"}]},"modes":[...],"up":[x,y,z]}. At most `max_points` points (an even
/// subsample of the valid ones).
nlohmann::json BuildViewerScene(const RunContext& ctx, std::size_t max_points);

/// "#rrggbb" of io::LabelColour(label).
std::string LabelHex(std::uint32_t label);

}  // namespace facet::pipeline::detail
