// The options every `asbuilt` command takes (before or after its name):
// where the server is, how to authenticate, how to print.
#pragma once

#include <functional>
#include <string>

#include "clients/cli/progress_bar.h"

namespace CLI {
class App;
}

namespace asbuilt::cli {

inline constexpr const char* kDefaultServer = "localhost:50051";

struct GlobalOptions {
  std::string server = kDefaultServer;  // --server / ASBUILT_SERVER
  std::string token;                    // --token / ASBUILT_TOKEN: sent as "authorization: Bearer <token>"
  bool tls = false;                     // --tls
  std::string ca_cert;                  // --ca-cert: PEM roots for TLS (implies --tls)
  bool json = false;                    // --json: one JSON document on stdout
  double timeout_seconds = 30;          // --timeout: per unary call; 0 = none
  int verbosity = 0;                    // -v (info), -vv (debug)
  bool quiet = false;                   // -q: warnings and errors only
  bool progress = false;                // --progress: draw progress even when stderr is not a terminal
  bool no_progress = false;             // --no-progress

  ProgressMode progress_mode() const {
    return no_progress ? ProgressMode::kNever : progress ? ProgressMode::kAlways : ProgressMode::kAuto;
  }
};

void AddGlobalOptions(CLI::App& app, GlobalOptions& options);
// spdlog to stderr, "asbuilt: message", at the level -v/-q ask for.
void ConfigureLogging(const GlobalOptions& options);

// What a command line resolved to: the options and the command to run.
struct CommandContext {
  GlobalOptions global;
  std::function<int()> action;  // returns the exit status
};

}  // namespace asbuilt::cli
