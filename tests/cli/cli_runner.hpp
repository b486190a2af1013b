#pragma once
// Runs the facet binary as a user would and captures its exit code, stdout and stderr.
#include <filesystem>
#include <string>

namespace facet::testing {

struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `facet ARGS` (ARGS is passed to /bin/sh, quote accordingly) with stdin from /dev/null.
CliRun RunFacet(const std::string& args);

}  // namespace facet::testing
