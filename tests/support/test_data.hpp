#pragma once
// Locating the shared real data sets and scratch folders for tests.
#include <filesystem>
#include <string>

namespace facet::testing {

/// ../shared/data (or $FACET_SHARED_DATA_DIR); empty path when it does not exist.
std::filesystem::path SharedDataDir();
/// SharedDataDir() / relative; calls GTEST_SKIP-able check: returns empty when missing.
std::filesystem::path SharedDataFile(const std::string& relative);
/// A fresh empty folder unique to the running test, removed by the OS temp cleaner.
std::filesystem::path ScratchDir();

}  // namespace facet::testing

/// Skips the current test when the shared data file is absent (a checkout without ../shared).
#define FACET_REQUIRE_SHARED(var, relative)                                      \
  const std::filesystem::path var = ::facet::testing::SharedDataFile(relative);  \
  if (var.empty()) GTEST_SKIP() << "shared data not available: " << (relative)
