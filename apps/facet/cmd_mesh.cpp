#include "cli_common.hpp"

namespace facet::cli {

// Placeholder until the subcommand lands: registered so that --help lists it.
void RegisterMesh(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("mesh", "(not yet available)");
  sub->callback([&action] { action = [] () -> CommandOutput { throw UsageError("mesh: not implemented yet"); }; });
}

}  // namespace facet::cli
