#pragma once
// Runs the facet binary as a user would and captures its exit code, stdout and stderr.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace facet::testing {

struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `facet ARGS` (ARGS is passed to /bin/sh, quote accordingly) with stdin from /dev/null.
CliRun RunFacet(const std::string& args);

/// The one JSON object a `--json` run printed on stdout; a failed expectation when the run did not
/// exit 0 (a parse error throws, failing the test).
nlohmann::json Json(const CliRun& run);

}  // namespace facet::testing
