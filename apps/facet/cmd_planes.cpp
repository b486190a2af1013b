#include "cli_common.hpp"

namespace facet::cli {

// Placeholder until the subcommand lands: registered so that --help lists it.
void RegisterPlanes(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("planes", "(not yet available)");
  sub->callback([&action] { action = [] () -> CommandOutput { throw UsageError("planes: not implemented yet"); }; });
}

}  // namespace facet::cli
