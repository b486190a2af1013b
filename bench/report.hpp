#pragma once
// What the table-writing benchmarks of bench/ share: their common command-line options (CLI11)
// and writing their table as markdown and JSON.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace facet::bench {

struct CommonOptions {
  std::filesystem::path out = "bench-results";  ///< folder of the tables
  int rounds = 5;                               ///< timed rounds after one warm-up round
};

/// Adds --out DIR and --rounds N (>= 1, default `o.rounds`) to `app`.
void AddCommonOptions(CLI::App& app, CommonOptions& o);

/// Writes OUT/STEM.md and OUT/STEM.json atomically (OUT created if missing), prints the markdown.
void WriteReport(const CommonOptions& o, const std::string& stem, const std::string& markdown,
                 const nlohmann::json& json);

}  // namespace facet::bench
