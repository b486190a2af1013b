// facet: command-line front end. Thin: parse, call the library, print.
#include <iostream>

#include "cli_common.hpp"
#include "facet/core/error.hpp"

namespace {

int Run(int argc, char** argv) {
  using namespace facet::cli;
  CLI::App app{"facet — compact, labelled 3D models from noisy range sensors"};
  app.require_subcommand(1);
  bool json = false;
  app.add_flag("--json", json, "print exactly one JSON object on stdout");
  Action action;
  RegisterInfo(app, action);
  RegisterConvert(app, action);
  RegisterSimulate(app, action);
  RegisterPlanes(app, action);
  RegisterEval(app, action);
  RegisterModel(app, action);
  RegisterMesh(app, action);
  RegisterRegister(app, action);
  RegisterRun(app, action);
  RegisterDemo(app, action);
  RegisterLabel(app, action);
  RegisterRefine(app, action);
  RegisterClassify(app, action);
  RegisterField(app, action);
  RegisterTof(app, action);
  RegisterOdometry(app, action);
  RegisterScanmatch(app, action);
  RegisterMap3d(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  // --json is accepted before or after the subcommand.
  for (const CLI::App* sub : app.get_subcommands()) {
    if (sub->get_option_no_throw("--json") != nullptr && sub->get_option("--json")->count() > 0) json = true;
    for (const CLI::App* subsub : sub->get_subcommands())
      if (subsub->get_option_no_throw("--json") != nullptr && subsub->get_option("--json")->count() > 0) json = true;
  }
  auto fail = [json](int code, const std::string& kind, const std::string& message) {
    std::cerr << "facet: " << message << "\n";
    if (json) std::cout << nlohmann::json{{"error", {{"kind", kind}, {"message", message}}}}.dump() << "\n";
    return code;
  };
  try {
    if (!action) return fail(kExitBadInput, "usage", "no subcommand ran");
    const auto print = [json](const CommandOutput& out) {
      if (json)
        std::cout << out.json.dump() << "\n";
      else if (!out.summary.empty())
        std::cout << out.summary << (out.summary.back() == '\n' ? "" : "\n");
    };
    try {
      print(action());
    } catch (const PartialFailure& e) {
      print(e.output);
      return kExitRuntime;
    }
    return kExitOk;
  } catch (const UsageError& e) {
    return fail(kExitBadInput, "usage", e.what());
  } catch (const facet::FormatError& e) {
    return fail(kExitBadInput, "format", e.what());
  } catch (const std::invalid_argument& e) {
    return fail(kExitBadInput, "invalid_argument", e.what());
  } catch (const facet::IoError& e) {
    return fail(kExitRuntime, "io", e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitRuntime, "memory", "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitRuntime, "runtime", e.what());
  }
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
