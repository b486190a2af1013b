#pragma once
// Internal helpers shared by the readers: a bounds-checked cursor over an in-memory file that
// knows its line number and byte offset, so every error can name where it happened.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "facet/core/error.hpp"

namespace facet::io::detail {

class TextCursor {
 public:
  TextCursor(std::string_view data, std::string name) : data_(data), name_(std::move(name)) {}

  bool AtEnd() const { return pos_ >= data_.size(); }
  std::size_t offset() const { return pos_; }
  std::size_t line() const { return line_; }  ///< 1-based number of the line NextLine returns next
  const std::string& name() const { return name_; }
  std::string_view rest() const { return data_.substr(pos_); }
  std::string_view data() const { return data_; }

  /// The next line without its terminator ("\n" or "\r\n"); advances past it.
  std::string_view NextLine() {
    const std::size_t start = pos_;
    const std::size_t nl = data_.find('\n', pos_);
    const std::size_t end = nl == std::string_view::npos ? data_.size() : nl;
    pos_ = nl == std::string_view::npos ? data_.size() : nl + 1;
    ++line_;
    std::string_view l = data_.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    last_line_ = line_ - 1;
    return l;
  }
  /// Line number of the line NextLine returned last.
  std::size_t last_line() const { return last_line_; }

  void Skip(std::size_t n) { pos_ = std::min(data_.size(), pos_ + n); }

  [[noreturn]] void FailLine(const std::string& message) const {
    throw FormatError::AtLine(name_, last_line_, message);
  }
  [[noreturn]] void FailByte(std::uint64_t offset, const std::string& message) const {
    throw FormatError::AtByte(name_, offset, message);
  }

 private:
  std::string_view data_;
  std::string name_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t last_line_ = 0;
};

/// Splits on spaces and tabs (and any other ASCII whitespace), dropping empty tokens.
inline std::vector<std::string_view> SplitWhitespace(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

/// Parses a double ("nan", "inf" accepted); false when the token is not entirely a number.
inline bool ParseDouble(std::string_view token, double& value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

/// Parses a signed 64-bit integer; false on junk or overflow.
inline bool ParseInt(std::string_view token, std::int64_t& value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

/// Little-endian scalar load from a buffer known to hold sizeof(T) bytes at p.
template <typename T>
inline T LoadLE(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;  // every supported target is little-endian (checked at configure time by the build)
}

/// Byte-swapped load for big-endian payloads.
template <typename T>
inline T LoadBE(const char* p) {
  char tmp[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) tmp[i] = p[sizeof(T) - 1 - i];
  T v;
  std::memcpy(&v, tmp, sizeof(T));
  return v;
}

}  // namespace facet::io::detail
