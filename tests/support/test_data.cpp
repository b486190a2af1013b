#include "support/test_data.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

namespace facet::testing {

std::filesystem::path SharedDataDir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("FACET_SHARED_DATA_DIR"); env != nullptr && *env != '\0')
    dir = env;
  else
    dir = FACET_DEFAULT_SHARED_DATA_DIR;
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) ? dir : std::filesystem::path();
}

std::filesystem::path SharedDataFile(const std::string& relative) {
  const std::filesystem::path dir = SharedDataDir();
  if (dir.empty()) return {};
  const std::filesystem::path p = dir / relative;
  std::error_code ec;
  return std::filesystem::exists(p, ec) ? p : std::filesystem::path();
}

std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "facet";
  for (char& c : name)
    if (c == '/') c = '_';
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("facet-test-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace facet::testing
