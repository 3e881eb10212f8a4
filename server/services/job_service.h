// asbuilt.v1.JobService: submit (validated, inputs resolved and checked for
// kind, dependencies on other jobs' artifacts recorded), get, list, cancel,
// and WatchJob, which streams a snapshot and then every change until the job
// ends.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

#include "asbuilt/v1/jobs.grpc.pb.h"
#include "server/services/caller_auth.h"
#include "server/services/proto_conversion.h"
#include "server/services/stream_slots.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::services {

struct JobServiceOptions {
  std::chrono::milliseconds watch_poll{200};  // how often a watch looks for changes
  std::function<void()> on_submit;            // wakes the scheduler
};

class JobServiceImpl final : public v1::JobService::Service {
 public:
  JobServiceImpl(storage::MetadataStore& store, const CallerAuth& auth, StreamSlots& streams,
                 JobServiceOptions options)
      : store_(store), auth_(auth), streams_(streams), options_(std::move(options)) {}

  grpc::Status SubmitJob(grpc::ServerContext* context, const v1::SubmitJobRequest* request,
                         v1::Job* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request, v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::Job* response) override;
  grpc::Status WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<v1::JobEvent>* writer) override;

  // Ends every watch now (UNAVAILABLE: the client watches again after the
  // restart), so a shutdown does not wait for jobs to finish.
  void StopWatches();

 private:
  Result<storage::JobRecord> OwnedJob(const Caller& caller, const std::string& id, std::string_view field);
  Status ResolveInput(const Caller& caller, const std::string& path, const v1::JobInput& input,
                      storage::DatasetKind expected, storage::JobRecord* record);
  Status ResolveInputs(const Caller& caller, const v1::SubmitJobRequest& request, storage::JobRecord* record);
  Result<v1::Job> Describe(const storage::JobRecord& record, bool with_messages);
  // Sleeps one poll interval; false when the watch must end.
  bool WaitForChange(grpc::ServerContext* context);

  storage::MetadataStore& store_;
  const CallerAuth& auth_;
  StreamSlots& streams_;
  JobServiceOptions options_;
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
};

}  // namespace asbuilt::services
