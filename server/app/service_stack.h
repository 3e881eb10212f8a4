// Everything one AsBuilt server process serves from, assembled once: the
// locked data directory, the metadata store, blobs, upload staging, the
// built-in job handlers, the scheduler and the gRPC services. asbuiltd puts
// it behind network ports; `asbuilt run` and tests put it behind an
// in-process channel, so every client goes through the same code path.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "core/common/error.h"

namespace grpc {
class Channel;
class Server;
class ServerBuilder;
}  // namespace grpc

namespace asbuilt::storage {
class BlobStore;
class MetadataStore;
}  // namespace asbuilt::storage

namespace asbuilt::app {

struct ServerLimits {
  uint64_t max_upload_bytes = uint64_t{256} << 30;  // one dataset file
  int max_open_uploads_per_owner = 64;              // incomplete uploads at once
  std::chrono::hours upload_expiry{24 * 7};         // an idle incomplete upload is discarded after this
  int max_concurrent_watches = 512;                 // WatchJob / download streams at once
};

struct StackOptions {
  int jobs = 1;             // jobs run at once
  int threads_per_job = 0;  // 0 = the machine's cores / jobs
  // Calls must carry "authorization: Bearer <secret>" of a stored API token
  // (asbuiltd sets this whenever it listens beyond loopback).
  bool require_token = false;
  ServerLimits limits;
  std::chrono::milliseconds poll_interval{1000};  // idle workers re-check the queue
  // Build the viewer's level-of-detail view of every point-cloud dataset
  // when it is registered (upload or job output), in the background, so its
  // first open in the dashboard is warm (asbuiltd; `asbuilt run` has no viewer).
  bool prepare_views = false;
};

class ServiceStack {
 public:
  // Opens (creating if needed) and locks the data directory, opens the store,
  // blobs and staging, registers the built-in handlers. kFailedPrecondition
  // when another server holds the directory.
  static Result<std::unique_ptr<ServiceStack>> Open(const std::filesystem::path& data_dir, StackOptions options);
  virtual ~ServiceStack() = default;

  // Re-queues jobs a dead server left running and starts the job workers.
  virtual Status Start() = 0;
  // Stops claiming jobs; running ones are re-queued unless they finish first.
  virtual void Stop() = 0;
  // Adds the Dataset, Job, Artifact and Health services to a builder (the
  // stack must outlive the server built from it).
  virtual void RegisterServices(grpc::ServerBuilder& builder) = 0;
  // Health reports NOT_SERVING from now on (during shutdown).
  virtual void SetServing(bool serving) = 0;
  // Prometheus text exposition (jobs by state and type, queue depth, uploads,
  // RPCs by method and code) for /metrics.
  virtual std::string MetricsText() = 0;

  virtual const StackOptions& options() const = 0;
  virtual const std::filesystem::path& data_dir() const = 0;
  virtual storage::MetadataStore& store() = 0;
  virtual storage::BlobStore& blobs() = 0;
};

// A gRPC server with no network port over a started stack, and a channel to
// it (asbuilt run, tests, the HTTP gateway's forwarding).
struct InProcessServer {
  std::unique_ptr<grpc::Server> server;
  std::shared_ptr<grpc::Channel> channel;
};
Result<InProcessServer> StartInProcessServer(ServiceStack& stack);

}  // namespace asbuilt::app
