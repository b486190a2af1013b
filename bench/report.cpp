#include "report.hpp"

#include <cstdio>

#include "facet/io/atomic_file.hpp"

namespace facet::bench {

void AddCommonOptions(CLI::App& app, CommonOptions& o) {
  app.add_option("--out", o.out, "folder of the tables (default " + o.out.string() + ")");
  app.add_option("--rounds", o.rounds, "timed rounds after one warm-up (default " + std::to_string(o.rounds) + ")")
      ->check(CLI::PositiveNumber);
}

void WriteReport(const CommonOptions& o, const std::string& stem, const std::string& markdown,
                 const nlohmann::json& json) {
  std::filesystem::create_directories(o.out);
  io::WriteFileAtomically(o.out / (stem + ".md"), markdown);
  io::WriteFileAtomically(o.out / (stem + ".json"), json.dump(2) + "\n");
  std::fputs(markdown.c_str(), stdout);
}

}  // namespace facet::bench
