#pragma once
/// \file Error types shared by every module.
///
/// Convention: bad *configuration* throws std::invalid_argument naming the field (see each
/// Validate()); bad *input data* read from a file throws FormatError naming the file and the
/// line or byte offset; data-dependent degeneracy (empty cloud, too few points) is not an
/// exception but a status in the result struct.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace facet {

/// A file or stream that does not follow its format. what() reads
/// "FILE:LINE: message" or "FILE: byte OFFSET: message".
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& file, const std::string& location, const std::string& message)
      : std::runtime_error(Compose(file, location, message)), file_(file), location_(location) {}

  /// Error at a 1-based text line.
  static FormatError AtLine(const std::string& file, std::size_t line, const std::string& message) {
    return FormatError(file, std::to_string(line), message);
  }
  /// Error at a 0-based byte offset.
  static FormatError AtByte(const std::string& file, std::uint64_t offset, const std::string& message) {
    return FormatError(file, "byte " + std::to_string(offset), message);
  }
  /// Error about the file as a whole.
  static FormatError InFile(const std::string& file, const std::string& message) {
    return FormatError(file, "", message);
  }

  const std::string& file() const { return file_; }
  const std::string& location() const { return location_; }

 private:
  static std::string Compose(const std::string& file, const std::string& location,
                             const std::string& message) {
    return location.empty() ? file + ": " + message : file + ":" + location + ": " + message;
  }
  std::string file_;
  std::string location_;
};

/// A file that cannot be opened, read or written (missing, permissions, disk full).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace facet
