#pragma once
// Line-by-line reading of the small text files of this module (label maps, models): tokens of
// each non-blank, non-comment line with its 1-based number, and number parsing that names the
// file and line on failure.
#include <charconv>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/error.hpp"

namespace facet::classify::detail {

struct Line {
  std::size_t number = 0;
  std::vector<std::string_view> tokens;
};

/// Splits `text` into lines of whitespace-separated tokens; text after '#' is a comment.
std::vector<Line> TokenLines(std::string_view text);

/// Parses a whole token as T (integer or floating point) or throws FormatError at `line`.
template <typename T>
T ParseToken(std::string_view token, const std::string& file, std::size_t line, const char* what) {
  T value{};
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size())
    throw FormatError::AtLine(file, line,
                              std::string(what) + " is not a valid number: '" + std::string(token) + "'");
  return value;
}

}  // namespace facet::classify::detail
