#include <CLI/CLI.hpp>

#include "clients/cli/commands.h"
#include "clients/cli/exit_codes.h"

namespace asbuilt::cli {

void AddClientCommands(CLI::App& app, CommandContext& context) {
  // Global options are accepted after the command name too
  // (`asbuilt datasets --json`): subcommands created from now on inherit it.
  app.fallthrough();
  app.require_subcommand(1);
  app.footer(std::string(ExitCodesHelp()) +
             "\n\nEnvironment: ASBUILT_SERVER, ASBUILT_TOKEN (as --server, --token); uploads keep resume records in "
             "$XDG_CACHE_HOME/asbuilt/uploads.\nSee docs/cli.md.");
  AddGlobalOptions(app, context.global);
  AddServeCommand(app, context);
  AddUploadCommand(app, context);
  AddDatasetCommands(app, context);
  AddSubmitCommand(app, context);
  AddJobCommands(app, context);
  AddFetchCommand(app, context);
}

}  // namespace asbuilt::cli
