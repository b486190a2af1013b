#pragma once
/// \file Atomic file output: the content goes to a temporary file beside the target, is flushed,
/// then renamed over the target, so an interrupted run never leaves a half-written file.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace facet::io {

/// Calls `write` with a binary stream on a temporary file in the target's folder, then renames
/// it to `path`. Throws IoError naming the path when the file cannot be created, written or
/// renamed; the temporary file is removed on any failure (also when `write` throws).
void WriteAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// Convenience: writes `content` atomically.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file into memory; throws IoError naming the path when it cannot be read.
/// Files above `max_bytes` are refused (IoError) instead of allocated.
std::string ReadWholeFile(const std::filesystem::path& path, std::uint64_t max_bytes = 4ull << 30);

}  // namespace facet::io
