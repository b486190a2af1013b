#pragma once
// File-name helpers shared by the io readers.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace facet::io::detail {

/// The extension of `path` with its dot, lower-cased (".pcd"); empty when there is none.
inline std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace facet::io::detail
