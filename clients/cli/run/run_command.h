// `asbuilt run TYPE --in FILE... --out DIR [params]` (in_process_run.h).
#pragma once

#include "clients/cli/global_options.h"

namespace CLI {
class App;
}

namespace asbuilt::cli {

void AddRunCommand(CLI::App& app, CommandContext& context);

}  // namespace asbuilt::cli
