// asbuilt: the AsBuilt command-line client (docs/cli.md). The commands live
// in the asbuilt_client_cli library; this file only assembles and parses.
#include <CLI/CLI.hpp>

#include "clients/cli/commands.h"
#include "clients/cli/exit_codes.h"
#include "server/api/version.h"

#ifdef ASBUILT_CLI_WITH_RUN
#include "clients/cli/run/run_command.h"
#endif

int main(int argc, char** argv) {
  using namespace asbuilt::cli;
  CLI::App app{"asbuilt: upload scans, run jobs and fetch their results from an AsBuilt server (asbuiltd)"};
  app.set_version_flag("--version", std::string(asbuilt::api::ServerVersion()));
  CommandContext context;
  AddClientCommands(app, context);
#ifdef ASBUILT_CLI_WITH_RUN
  AddRunCommand(app, context);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // help and --version print to stdout and are not errors
    return code == 0 ? ToInt(ExitCode::kOk) : ToInt(ExitCode::kUsage);
  }
  ConfigureLogging(context.global);
  return context.action ? context.action() : ToInt(ExitCode::kUsage);
}
