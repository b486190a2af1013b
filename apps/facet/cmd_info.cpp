#include "cli_common.hpp"

namespace facet::cli {

// Placeholder until the subcommand lands: registered so that --help lists it.
void RegisterInfo(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("info", "(not yet available)");
  sub->callback([&action] { action = [] () -> CommandOutput { throw UsageError("info: not implemented yet"); }; });
}

}  // namespace facet::cli
