// The `asbuilt` subcommands. Each Add*Command creates its subcommand on the
// app with its own options and, when chosen, sets context.action to run it
// (after parsing, so the global options are known by then).
#pragma once

#include "clients/cli/global_options.h"

namespace CLI {
class App;
}

namespace asbuilt::cli {

void AddServeCommand(CLI::App& app, CommandContext& context);
void AddUploadCommand(CLI::App& app, CommandContext& context);
void AddDatasetCommands(CLI::App& app, CommandContext& context);  // datasets, dataset, delete, download
void AddSubmitCommand(CLI::App& app, CommandContext& context);
void AddJobCommands(CLI::App& app, CommandContext& context);  // jobs, job, watch, cancel
void AddFetchCommand(CLI::App& app, CommandContext& context);

// The top-level app with every client command and the global options
// (`run`, which needs the server library, is added by the caller).
void AddClientCommands(CLI::App& app, CommandContext& context);

}  // namespace asbuilt::cli
