// asbuiltd: the AsBuilt job server. Serves the gRPC API (proto/asbuilt/v1)
// on --listen and the HTTP gateway (REST/JSON, gRPC-web, /healthz,
// /metrics) on --http-listen, keeps its state in --data-dir, stops cleanly
// on SIGTERM or SIGINT.
//
//   asbuiltd [--listen 127.0.0.1:50051] [--http-listen 127.0.0.1:8080|off] [--data-dir DIR] [--jobs N]
//            [--threads-per-job N] [--tls-cert PEM --tls-key PEM] [--require-token] [--static-dir DIR]
//            [--cors-origin ORIGIN]... [--max-upload-gb N]
//   asbuiltd tokens add NAME [--quota-gb N]  |  asbuiltd tokens list
//
// stdout carries "listening on HOST:PORT" (gRPC) and "http listening on
// HOST:PORT" once calls are accepted (with port 0 they name the port the OS
// chose); logs go to stderr. API tokens are required whenever an address is
// beyond loopback. Exit codes: 0 clean stop, 1 could not start, 2 bad flags.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <string>
#include <system_error>

#include "server/api/version.h"
#include "server/asbuiltd/daemon.h"
#include "server/asbuiltd/token_command.h"
#include "server/storage/data_directory.h"

namespace {

using asbuilt::daemon::kExitFailure;
using asbuilt::daemon::kExitOk;
using asbuilt::daemon::kExitUsage;

struct Flags {
  std::string listen = "127.0.0.1:50051";
  std::string http_listen = "127.0.0.1:8080";
  std::string data_dir;  // empty: the per-user default
  int jobs = 1;
  int threads_per_job = 0;
  std::string log_level = "info";
  std::string tls_cert;
  std::string tls_key;
  bool require_token = false;
  std::string static_dir;
  std::vector<std::string> cors_origins;
  double max_upload_gb = 256.0;
  asbuilt::daemon::TokenCommand token;
};

void AddServeFlags(CLI::App& app, Flags& flags) {
  app.add_option("--listen", flags.listen, "gRPC: HOST:PORT or [IPV6]:PORT; port 0 = any free port")
      ->capture_default_str();
  app.add_option("--http-listen", flags.http_listen,
                 "HTTP gateway (REST/JSON, gRPC-web, /healthz, /metrics): HOST:PORT, or \"off\"")
      ->capture_default_str();
  app.add_option("--jobs", flags.jobs, "jobs run at once")->check(CLI::Range(1, 256))->capture_default_str();
  app.add_option("--threads-per-job", flags.threads_per_job, "threads each job uses; 0 = cores / jobs")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--tls-cert", flags.tls_cert, "PEM certificate chain: serve gRPC and HTTP over TLS");
  app.add_option("--tls-key", flags.tls_key, "PEM private key of --tls-cert");
  app.add_flag("--require-token", flags.require_token,
               "require API tokens even on loopback (always required beyond loopback)");
  app.add_option("--static-dir", flags.static_dir, "folder the gateway serves at / (the web dashboard)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--cors-origin", flags.cors_origins, "browser origin allowed to call the gateway (repeatable; *)");
  app.add_option("--max-upload-gb", flags.max_upload_gb, "largest dataset file accepted")
      ->check(CLI::Range(0.000001, 100000.0))
      ->capture_default_str();
}

void AddFlags(CLI::App& app, Flags& flags) {
  AddServeFlags(app, flags);
  app.add_option("--data-dir", flags.data_dir,
                 "folder for datasets, jobs and artifacts (default $XDG_DATA_HOME/asbuilt or "
                 "~/.local/share/asbuilt); created when missing");
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.set_version_flag("--version", std::string(asbuilt::api::ServerVersion()));
  // --data-dir and --log-level may also follow the subcommand.
  app.fallthrough();
  CLI::App* tokens = app.add_subcommand("tokens", "manage API tokens (works while the server runs)");
  tokens->fallthrough();
  tokens->require_subcommand(1);
  CLI::App* add = tokens->add_subcommand("add", "create a token and print its secret once");
  add->add_option("NAME", flags.token.name, "who or what uses it")->required();
  add->add_option("--quota-gb", flags.token.quota_gb, "upload quota; 0 = unlimited")->capture_default_str();
  add->callback([&flags] { flags.token.action = asbuilt::daemon::TokenCommand::Action::kAdd; });
  tokens->add_subcommand("list", "list tokens (never their secrets)")->callback([&flags] {
    flags.token.action = asbuilt::daemon::TokenCommand::Action::kList;
  });
}

asbuilt::Result<std::filesystem::path> DataDirFrom(const std::string& flag) {
  if (flag.empty()) {
    auto fallback = asbuilt::storage::DataDirectory::DefaultRoot();
    if (!fallback.ok()) return asbuilt::MakeError(fallback.error().code, fallback.error().message + " (give --data-dir)");
    return fallback;
  }
  std::error_code ec;
  auto absolute = std::filesystem::absolute(flag, ec);
  if (ec) return asbuilt::MakeError(asbuilt::ErrorCode::kInvalidArgument, "--data-dir " + flag + ": " + ec.message());
  return absolute;
}

// kExitOk with `options` filled, or the exit code of a usage error.
int DaemonOptionsFrom(const Flags& flags, asbuilt::daemon::DaemonOptions* options) {
  auto listen = asbuilt::api::ParseListenAddress(flags.listen);
  if (!listen.ok()) {
    spdlog::error("{}", listen.error().message);
    return kExitUsage;
  }
  options->listen = *listen;
  if (flags.http_listen != "off") {
    auto http = asbuilt::api::ParseListenAddress(flags.http_listen, "--http-listen");
    if (!http.ok()) {
      spdlog::error("{}", http.error().message);
      return kExitUsage;
    }
    options->http = *http;
  }
  if (flags.tls_cert.empty() != flags.tls_key.empty()) {
    spdlog::error("--tls-cert and --tls-key go together");
    return kExitUsage;
  }
  options->tls = {flags.tls_cert, flags.tls_key};
  options->static_dir = flags.static_dir;
  options->cors_origins = flags.cors_origins;
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace asbuilt::daemon;
  // Before any thread exists, so every thread inherits the blocked mask.
  BlockShutdownSignals();
  spdlog::set_default_logger(spdlog::stderr_color_mt("asbuiltd"));
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%^%l%$] %v");

  CLI::App app{"asbuiltd: the AsBuilt job server"};
  Flags flags;
  AddFlags(app, flags);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version to stdout, errors to stderr
    return code == 0 ? kExitOk : kExitUsage;
  }
  spdlog::set_level(spdlog::level::from_str(flags.log_level));
  auto data_dir = DataDirFrom(flags.data_dir);
  if (!data_dir.ok()) {
    spdlog::error("{}", data_dir.error().message);
    return kExitUsage;
  }
  if (app.got_subcommand("tokens")) return RunTokenCommand(flags.token, *data_dir);

  DaemonOptions options;
  if (int code = DaemonOptionsFrom(flags, &options); code != kExitOk) return code;
  asbuilt::app::StackOptions stack_options;
  stack_options.jobs = flags.jobs;
  stack_options.threads_per_job = flags.threads_per_job;
  stack_options.require_token = flags.require_token || NeedsTokens(options);
  stack_options.limits.max_upload_bytes = static_cast<uint64_t>(std::llround(flags.max_upload_gb * 1e9));
  stack_options.prepare_views = true;  // the dashboard's first open of an uploaded cloud is warm
  // The data directory is held (flock) for the whole life of the process,
  // so two servers never share one; its database is created or migrated
  // now, so a broken or newer-schema store stops the server at start-up.
  auto stack = asbuilt::app::ServiceStack::Open(*data_dir, stack_options);
  if (!stack.ok()) {
    spdlog::error("--data-dir {}: {}", data_dir->string(), stack.error().message);
    return kExitFailure;
  }
  return RunDaemon(options, **stack);
}
