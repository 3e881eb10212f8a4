#include "server/app/service_stack.h"

#include <fmt/format.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include "asbuilt/v1/datasets.pb.h"
#include "server/api/health_service.h"
#include "server/api/version.h"
#include "server/app/blob_collector.h"
#include "server/app/malformed_request_status.h"
#include "server/app/rpc_metrics.h"
#include "server/handlers/builtin_handlers.h"
#include "server/inspect/dataset_inspector.h"
#include "server/jobs/scheduler.h"
#include "server/services/artifact_service.h"
#include "server/services/dataset_service.h"
#include "server/services/job_service.h"
#include "server/storage/blob_store.h"
#include "server/storage/data_directory.h"
#include "server/storage/sqlite_metadata_store.h"
#include "server/storage/upload_staging.h"
#include "server/views/view_prebuilder.h"
#include "server/views/view_service.h"

namespace asbuilt::app {
namespace {

constexpr auto kSweepInterval = std::chrono::minutes(1);
constexpr auto kCollectInterval = std::chrono::hours(1);

int64_t NowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int EffectiveThreadsPerJob(const StackOptions& options) {
  if (options.threads_per_job > 0) return options.threads_per_job;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, options.jobs));
}

services::DatasetInspector MakeInspector() {
  services::DatasetInspector inspector;
  inspector.inspect = [](storage::DatasetKind kind, const std::filesystem::path& file) {
    return inspect::InspectDataset(kind, file);
  };
  inspector.media_type = [](std::string_view format) { return inspect::MediaTypeForFormat(format); };
  return inspector;
}

class ServiceStackImpl final : public ServiceStack {
 public:
  ServiceStackImpl(StackOptions options, std::unique_ptr<storage::DataDirectory> dir)
      : options_(std::move(options)), dir_(std::move(dir)), root_(dir_->root()), blobs_(*dir_) {}

  Status Init() {
    storage::SqliteMetadataStoreOptions store_options;
    store_options.blob_exists = [this](std::string_view sha) { return blobs_.Exists(sha); };
    store_options.on_dataset_inserted = [this](const storage::DatasetRecord& dataset) {
      if (prebuilder_) prebuilder_->Enqueue(dataset);
    };
    auto store = storage::SqliteMetadataStore::Open(dir_->database_path(), store_options);
    if (!store.ok()) return store.error();
    store_ = std::move(*store);
    storage::UploadLimits upload_limits;
    upload_limits.max_upload_bytes = options_.limits.max_upload_bytes;
    staging_ = std::make_unique<storage::UploadStaging>(*dir_, blobs_, upload_limits);
    if (auto st = handlers::RegisterBuiltinHandlers(handlers_); !st.ok()) return st;

    jobs::SchedulerOptions scheduling;
    scheduling.concurrent_jobs = options_.jobs;
    scheduling.threads_per_job = EffectiveThreadsPerJob(options_);
    scheduling.poll_interval = options_.poll_interval;
    scheduler_ = std::make_unique<jobs::Scheduler>(*store_, blobs_, handlers_, scheduling);

    auth_ = std::make_unique<services::CallerAuth>(*store_, options_.require_token);
    streams_ = std::make_unique<services::StreamSlots>(options_.limits.max_concurrent_watches);
    services::UploadPolicy policy;
    policy.max_upload_bytes = options_.limits.max_upload_bytes;
    policy.max_open_uploads_per_owner = options_.limits.max_open_uploads_per_owner;
    policy.expiry = options_.limits.upload_expiry;
    uploads_ = std::make_unique<services::UploadManager>(*store_, blobs_, *staging_, MakeInspector(), policy);
    datasets_ = std::make_unique<services::DatasetServiceImpl>(*store_, blobs_, *uploads_, *auth_, *streams_);
    services::JobServiceOptions job_options;
    job_options.on_submit = [this] { scheduler_->Wake(); };
    jobs_ = std::make_unique<services::JobServiceImpl>(*store_, *auth_, *streams_, job_options);
    artifacts_ = std::make_unique<services::ArtifactServiceImpl>(*store_, blobs_, *auth_, *streams_);
    views_ = std::make_unique<views::ViewServiceImpl>(*store_, blobs_, *auth_);
    if (options_.prepare_views) prebuilder_ = std::make_unique<views::ViewPrebuilder>(views_->cache());
    health_ = std::make_unique<api::HealthService>(std::string(api::ServerVersion()), [this] {
      api::QueueCounts counts;
      if (auto c = scheduler_->Counts(); c.ok()) {
        counts.queued = static_cast<uint32_t>(c->queued);
        counts.running = static_cast<uint32_t>(c->running);
      }
      return counts;
    });
    return Status::Ok();
  }

  ~ServiceStackImpl() override { Stop(); }

  Status Start() override {
    if (auto st = uploads_->Repair(); !st.ok()) return st;
    if (auto st = scheduler_->Start(); !st.ok()) return st;
    sweeper_ = std::thread([this] { SweepLoop(); });
    spdlog::info("service stack on {}: {} job(s) at once, {} thread(s) each, tokens {}", root_.string(), options_.jobs,
                 EffectiveThreadsPerJob(options_), options_.require_token ? "required" : "optional");
    return Status::Ok();
  }

  void Stop() override {
    SetServing(false);
    {
      std::lock_guard<std::mutex> lock(sweep_mutex_);
      stopping_ = true;
      sweep_cv_.notify_all();
    }
    if (sweeper_.joinable()) sweeper_.join();
    if (scheduler_) scheduler_->Stop();
    if (prebuilder_) prebuilder_->Stop();
  }

  void RegisterServices(grpc::ServerBuilder& builder) override {
    builder.RegisterService(datasets_.get());
    builder.RegisterService(jobs_.get());
    builder.RegisterService(artifacts_.get());
    builder.RegisterService(views_.get());
    builder.RegisterService(health_.get());
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
    // Status fix-up first, so the metrics count the code the client gets.
    interceptors.push_back(NewMalformedRequestStatusFactory());
    interceptors.push_back(rpc_metrics_.NewInterceptorFactory());
    builder.experimental().SetInterceptorCreators(std::move(interceptors));
  }

  void SetServing(bool serving) override {
    if (health_) health_->SetServing(serving);
    if (!serving && jobs_) jobs_->StopWatches();
  }

  std::string MetricsText() override;

  const StackOptions& options() const override { return options_; }
  const std::filesystem::path& data_dir() const override { return root_; }
  storage::MetadataStore& store() override { return *store_; }
  storage::BlobStore& blobs() override { return blobs_; }

 private:
  void SweepLoop() {
    std::unique_lock<std::mutex> lock(sweep_mutex_);
    while (!stopping_) {
      sweep_cv_.wait_for(lock, kSweepInterval, [this] { return stopping_; });
      if (stopping_) return;
      lock.unlock();
      auto expired = uploads_->ExpireIdle(NowMicros());
      if (!expired.ok()) spdlog::warn("upload expiry: {}", expired.error().ToString());
      if (std::chrono::steady_clock::now() >= next_collection_) {
        auto collected = CollectUnreferencedBlobs(*store_, blobs_);
        if (!collected.ok()) spdlog::warn("blob collection: {}", collected.error().ToString());
        next_collection_ = std::chrono::steady_clock::now() + kCollectInterval;
      }
      lock.lock();
    }
  }

  StackOptions options_;
  std::unique_ptr<storage::DataDirectory> dir_;
  std::filesystem::path root_;
  storage::BlobStore blobs_;
  std::unique_ptr<storage::SqliteMetadataStore> store_;
  std::unique_ptr<storage::UploadStaging> staging_;
  jobs::HandlerRegistry handlers_;
  std::unique_ptr<jobs::Scheduler> scheduler_;
  std::unique_ptr<services::CallerAuth> auth_;
  std::unique_ptr<services::StreamSlots> streams_;
  std::unique_ptr<services::UploadManager> uploads_;
  std::unique_ptr<services::DatasetServiceImpl> datasets_;
  std::unique_ptr<services::JobServiceImpl> jobs_;
  std::unique_ptr<services::ArtifactServiceImpl> artifacts_;
  std::unique_ptr<views::ViewServiceImpl> views_;
  std::unique_ptr<views::ViewPrebuilder> prebuilder_;  // after views_: stopped and destroyed before it
  std::unique_ptr<api::HealthService> health_;
  RpcMetrics rpc_metrics_;
  std::thread sweeper_;
  std::chrono::steady_clock::time_point next_collection_ = std::chrono::steady_clock::now() + kSweepInterval;
  std::mutex sweep_mutex_;
  std::condition_variable sweep_cv_;
  bool stopping_ = false;
};

std::string ServiceStackImpl::MetricsText() {
  std::string out;
  out += "# HELP asbuilt_jobs Jobs in the store, by type and state.\n# TYPE asbuilt_jobs gauge\n";
  if (auto counts = store_->CountJobs(); counts.ok()) {
    std::map<std::string, int64_t> queue;
    for (const auto& c : *counts) {
      out += fmt::format("asbuilt_jobs{{type=\"{}\",state=\"{}\"}} {}\n", c.type, storage::JobStateName(c.state),
                         c.count);
      if (c.state == storage::JobState::kQueued || c.state == storage::JobState::kRunning) {
        queue[std::string(storage::JobStateName(c.state))] += c.count;
      }
    }
    out += "# HELP asbuilt_queue_jobs Jobs waiting for or holding a worker.\n# TYPE asbuilt_queue_jobs gauge\n";
    out += fmt::format("asbuilt_queue_jobs{{state=\"queued\"}} {}\n", queue["queued"]);
    out += fmt::format("asbuilt_queue_jobs{{state=\"running\"}} {}\n", queue["running"]);
  }
  out += "# HELP asbuilt_job_workers Jobs this server runs at once.\n# TYPE asbuilt_job_workers gauge\n";
  out += fmt::format("asbuilt_job_workers {}\n", options_.jobs);
  out += "# HELP asbuilt_upload_bytes_received_total Upload bytes accepted.\n";
  out += "# TYPE asbuilt_upload_bytes_received_total counter\n";
  out += fmt::format("asbuilt_upload_bytes_received_total {}\n", datasets_->bytes_received());
  out += "# HELP asbuilt_streams_in_use Watches and downloads open now.\n# TYPE asbuilt_streams_in_use gauge\n";
  out += fmt::format("asbuilt_streams_in_use {}\n", streams_->in_use());
  out += fmt::format("asbuilt_streams_capacity {}\n", streams_->capacity());
  if (auto free = dir_->AvailableBytes(); free.ok()) {
    out += "# HELP asbuilt_data_dir_free_bytes Free space for the data directory.\n";
    out += "# TYPE asbuilt_data_dir_free_bytes gauge\n";
    out += fmt::format("asbuilt_data_dir_free_bytes {}\n", *free);
  }
  out += rpc_metrics_.Text();
  return out;
}

}  // namespace

Result<std::unique_ptr<ServiceStack>> ServiceStack::Open(const std::filesystem::path& data_dir, StackOptions options) {
  if (options.jobs < 1 || options.jobs > 256) {
    return MakeError(ErrorCode::kInvalidArgument, "jobs: must be 1..256, got " + std::to_string(options.jobs));
  }
  if (options.threads_per_job < 0 || options.threads_per_job > 1024) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "threads_per_job: must be 0 (auto) or 1..1024, got " + std::to_string(options.threads_per_job));
  }
  auto dir = storage::DataDirectory::Open(data_dir);
  if (!dir.ok()) return dir.error();
  auto stack = std::make_unique<ServiceStackImpl>(std::move(options), std::move(*dir));
  if (auto st = stack->Init(); !st.ok()) return st.error();
  return std::unique_ptr<ServiceStack>(std::move(stack));
}

Result<InProcessServer> StartInProcessServer(ServiceStack& stack) {
  grpc::ServerBuilder builder;
  builder.SetMaxReceiveMessageSize(8 << 20);
  builder.SetMaxSendMessageSize(8 << 20);
  stack.RegisterServices(builder);
  InProcessServer out;
  out.server = builder.BuildAndStart();
  if (out.server == nullptr) return MakeError(ErrorCode::kInternal, "could not start the in-process gRPC server");
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(8 << 20);
  args.SetMaxSendMessageSize(8 << 20);
  out.channel = out.server->InProcessChannel(args);
  return out;
}

}  // namespace asbuilt::app
