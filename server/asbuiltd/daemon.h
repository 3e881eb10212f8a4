// The server process: serves the API on one address until SIGTERM or SIGINT,
// then stops accepting calls, lets the ones in flight finish (bounded) and
// returns.
#pragma once

#include <chrono>
#include <filesystem>

#include "server/api/listen_address.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::daemon {

struct DaemonOptions {
  api::ListenAddress listen;          // port 0: an ephemeral port
  std::filesystem::path data_dir;     // opened and locked by the caller (storage::DataDirectory)
  int jobs = 1;                       // jobs run at once
  int threads_per_job = 0;            // 0 = the machine's cores / jobs
  std::chrono::seconds shutdown_grace{10};  // in-flight calls get this long after a signal
};

// Exit codes of asbuiltd.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // could not start (address in use, data directory) or failed
inline constexpr int kExitUsage = 2;    // bad flags

// Blocks SIGTERM and SIGINT for the whole process (call before any thread
// starts, so every thread inherits the mask and the signals reach sigwait).
void BlockShutdownSignals();

// The opened state the daemon serves from (owned by the caller, which holds
// the data directory's lock for as long as they live).
struct DaemonStorage {
  storage::MetadataStore& store;
  storage::BlobStore& blobs;
};

// Starts the job scheduler (which first re-queues jobs a dead server left
// running) and serves until a shutdown signal; prints "listening on
// HOST:PORT" (the port actually bound) on stdout once the server accepts
// calls. Returns an exit code.
int RunDaemon(const DaemonOptions& options, DaemonStorage storage);

}  // namespace asbuilt::daemon
