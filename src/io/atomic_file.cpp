#include "facet/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "facet/core/error.hpp"

namespace facet::io {
namespace {

std::filesystem::path TemporaryBeside(const std::filesystem::path& path) {
  // Unique per process and call; no global mutable state beyond an atomic counter for uniqueness.
  static std::atomic<unsigned> counter{0};
  std::ostringstream name;
  name << "." << path.filename().string() << ".tmp." << ::getpid() << "." << counter.fetch_add(1);
  return path.parent_path() / name.str();
}

}  // namespace

void WriteAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path tmp = TemporaryBeside(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw IoError(path.string() + ": cannot create temporary file " + tmp.string());
      write(out);
      out.flush();
      if (!out) throw IoError(path.string() + ": write failed (disk full or I/O error)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw IoError(path.string() + ": cannot rename temporary file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  WriteAtomically(path, [content](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

std::string ReadWholeFile(const std::filesystem::path& path, std::uint64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError(path.string() + ": cannot determine file size");
  if (static_cast<std::uint64_t>(size) > max_bytes)
    throw IoError(path.string() + ": file of " + std::to_string(size) + " bytes exceeds the limit of " +
                  std::to_string(max_bytes));
  in.seekg(0, std::ios::beg);
  std::string data(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(data.data(), size)) throw IoError(path.string() + ": read failed");
  return data;
}

}  // namespace facet::io
