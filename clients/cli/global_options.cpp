#include "clients/cli/global_options.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

namespace asbuilt::cli {

void AddGlobalOptions(CLI::App& app, GlobalOptions& options) {
  app.add_option("--server", options.server, "HOST:PORT of asbuiltd")
      ->envname("ASBUILT_SERVER")
      ->capture_default_str()
      ->group("Connection");
  app.add_option("--token", options.token, "API token, sent as \"authorization: Bearer <token>\"")
      ->envname("ASBUILT_TOKEN")
      ->group("Connection");
  app.add_flag("--tls", options.tls, "connect with TLS (system roots unless --ca-cert)")->group("Connection");
  app.add_option("--ca-cert", options.ca_cert, "PEM file of the CA that signed the server's certificate (implies --tls)")
      ->group("Connection");
  app.add_option("--timeout", options.timeout_seconds, "seconds per request (not for streams); 0 = no limit")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str()
      ->group("Connection");
  app.add_flag("--json", options.json, "print one JSON document on stdout (protobuf JSON mapping)")->group("Output");
  app.add_flag("-v,--verbose", options.verbosity, "more log output on stderr (-vv: debug)")->group("Output");
  app.add_flag("-q,--quiet", options.quiet, "only warnings and errors on stderr")->group("Output");
  app.add_flag("--progress", options.progress, "draw progress bars even when stderr is not a terminal")->group("Output");
  app.add_flag("--no-progress", options.no_progress, "never draw progress bars")->group("Output");
}

void ConfigureLogging(const GlobalOptions& options) {
  auto logger = spdlog::stderr_color_mt("asbuilt");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("asbuilt: %^%v%$");
  spdlog::level::level_enum level = spdlog::level::info;
  if (options.quiet) level = spdlog::level::warn;
  if (options.verbosity == 1) level = spdlog::level::debug;
  if (options.verbosity >= 2) level = spdlog::level::trace;
  spdlog::set_level(level);
}

}  // namespace asbuilt::cli
