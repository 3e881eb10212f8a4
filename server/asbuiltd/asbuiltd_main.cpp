// asbuiltd: the AsBuilt job server. Serves the gRPC API (proto/asbuilt/v1)
// on --listen, keeps its state in --data-dir, stops cleanly on SIGTERM or
// SIGINT.
//
//   asbuiltd [--listen 127.0.0.1:50051] [--data-dir DIR] [--jobs N] [--threads-per-job N]
//
// stdout carries one line, "listening on HOST:PORT", once calls are
// accepted (with --listen HOST:0 it names the port the OS chose); logs go
// to stderr. Exit codes: 0 clean stop, 1 could not start, 2 bad flags.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <string>
#include <system_error>

#include "server/api/version.h"
#include "server/asbuiltd/daemon.h"
#include "server/storage/blob_store.h"
#include "server/storage/data_directory.h"
#include "server/storage/sqlite_metadata_store.h"

namespace {

struct Flags {
  std::string listen = "127.0.0.1:50051";
  std::string data_dir;  // empty: the per-user default
  int jobs = 1;
  int threads_per_job = 0;
  std::string log_level = "info";
};

void AddFlags(CLI::App& app, Flags& flags) {
  app.add_option("--listen", flags.listen, "HOST:PORT or [IPV6]:PORT to serve on; port 0 = any free port")
      ->capture_default_str();
  app.add_option("--data-dir", flags.data_dir,
                 "folder for datasets, jobs and artifacts (default $XDG_DATA_HOME/asbuilt or "
                 "~/.local/share/asbuilt); created when missing");
  app.add_option("--jobs", flags.jobs, "jobs run at once")->check(CLI::Range(1, 256))->capture_default_str();
  app.add_option("--threads-per-job", flags.threads_per_job, "threads each job uses; 0 = cores / jobs")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.set_version_flag("--version", std::string(asbuilt::api::ServerVersion()));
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

  asbuilt::Result<asbuilt::api::ListenAddress> listen = asbuilt::api::ParseListenAddress(flags.listen);
  if (!listen.ok()) {
    spdlog::error("{}", listen.error().message);
    return kExitUsage;
  }
  DaemonOptions options;
  options.listen = *listen;
  options.jobs = flags.jobs;
  options.threads_per_job = flags.threads_per_job;
  if (flags.data_dir.empty()) {
    asbuilt::Result<std::filesystem::path> fallback = asbuilt::storage::DataDirectory::DefaultRoot();
    if (!fallback.ok()) {
      spdlog::error("{} (give --data-dir)", fallback.error().message);
      return kExitUsage;
    }
    options.data_dir = *fallback;
  } else {
    std::error_code ec;
    options.data_dir = std::filesystem::absolute(flags.data_dir, ec);
    if (ec) {
      spdlog::error("--data-dir {}: {}", flags.data_dir, ec.message());
      return kExitUsage;
    }
  }
  // The data directory is held (flock) for the whole life of the process,
  // so two servers never share one; its database is created or migrated
  // now, so a broken or newer-schema store stops the server at start-up.
  auto data_dir = asbuilt::storage::DataDirectory::Open(options.data_dir);
  if (!data_dir.ok()) {
    spdlog::error("--data-dir {}: {}", options.data_dir.string(), data_dir.error().message);
    return kExitFailure;
  }
  asbuilt::storage::BlobStore blobs(**data_dir);
  asbuilt::storage::SqliteMetadataStoreOptions store_options;
  store_options.blob_exists = [&blobs](std::string_view sha256) { return blobs.Exists(sha256); };
  auto metadata = asbuilt::storage::SqliteMetadataStore::Open((*data_dir)->database_path(), store_options);
  if (!metadata.ok()) {
    spdlog::error("{}: {}", (*data_dir)->database_path().string(), metadata.error().message);
    return kExitFailure;
  }
  return RunDaemon(options, {**metadata, blobs});
}
