#include "cli_common.hpp"

namespace facet::cli {

// Placeholder until the subcommand lands: registered so that --help lists it.
void RegisterModel(CLI::App& app, Action& action) {
  CLI::App* sub = app.add_subcommand("model", "(not yet available)");
  sub->callback([&action] { action = [] () -> CommandOutput { throw UsageError("model: not implemented yet"); }; });
}

}  // namespace facet::cli
