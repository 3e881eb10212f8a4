#include "server/services/job_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <deque>

#include "server/api/job_type_names.h"
#include "server/api/job_validation.h"
#include "server/api/status_mapping.h"
#include "server/storage/safe_names.h"

namespace asbuilt::services {
namespace {

constexpr int kDefaultPageSize = 50;
constexpr int kMessagesInJob = 100;  // Job.messages: the latest 100
constexpr int kMessagePage = 1000;

grpc::Status ToStatus(const Error& error) { return api::ToGrpcStatus(error); }

Error Invalid(const std::string& text) { return MakeError(ErrorCode::kInvalidArgument, text); }
Error Precondition(const std::string& text) { return MakeError(ErrorCode::kFailedPrecondition, text); }

// The primary input's kind (see JobType in jobs.proto).
storage::DatasetKind PrimaryKind(v1::JobType type) {
  return type == v1::JOB_TYPE_RECONSTRUCT ? storage::DatasetKind::kImageSet : storage::DatasetKind::kPointCloud;
}

// Whether an artifact's name says it holds data of `kind`.
bool ArtifactLooksLike(std::string_view name, storage::DatasetKind kind) {
  auto ends = [&](std::string_view ext) {
    return name.size() > ext.size() && name.substr(name.size() - ext.size()) == ext;
  };
  switch (kind) {
    case storage::DatasetKind::kPointCloud: return ends(".ply") || ends(".las") || ends(".pcd") || ends(".xyz");
    case storage::DatasetKind::kImageSet: return ends(".tar") || ends(".zip") || ends(".tar.gz") || ends(".tgz");
    case storage::DatasetKind::kDesignModel: return ends(".ifc") || ends(".json");
    case storage::DatasetKind::kPipeCatalog: return ends(".csv") || ends(".json");
  }
  return false;
}

bool IsTerminal(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_CANCELLED;
}

}  // namespace

Result<storage::JobRecord> JobServiceImpl::OwnedJob(const Caller& caller, const std::string& id,
                                                    std::string_view field) {
  if (auto st = storage::ValidateId(id, storage::IdKind::kJob, field); !st.ok()) return st.error();
  auto job = store_.GetJob(id);
  if (!job.ok()) return job.error();
  if (job->owner != caller.owner) return MakeError(ErrorCode::kNotFound, "job " + id + " not found");
  return job;
}

Status JobServiceImpl::ResolveInput(const Caller& caller, const std::string& path, const v1::JobInput& input,
                                    storage::DatasetKind expected, storage::JobRecord* record) {
  const std::string type = record->type;
  if (input.source_case() == v1::JobInput::kDatasetId) {
    const std::string& id = input.dataset_id();
    auto dataset = store_.GetDataset(id);
    if ((!dataset.ok() && dataset.error().code == ErrorCode::kNotFound) || (dataset.ok() && dataset->owner != caller.owner)) {
      return MakeError(ErrorCode::kNotFound, path + ".dataset_id: dataset " + id + " not found");
    }
    if (!dataset.ok()) return dataset.error();
    if (dataset->kind != expected) {
      return Precondition(path + ".dataset_id: dataset " + id + " (\"" + dataset->name + "\") is a " +
                          KindLabel(dataset->kind) + "; " + type + " needs a " + KindLabel(expected) + " here");
    }
    record->input_dataset_ids.push_back(id);
    return Status::Ok();
  }
  const v1::ArtifactRef& ref = input.artifact();
  auto job = store_.GetJob(ref.job_id());
  if ((!job.ok() && job.error().code == ErrorCode::kNotFound) || (job.ok() && job->owner != caller.owner)) {
    return MakeError(ErrorCode::kNotFound, path + ".artifact.job_id: job " + ref.job_id() + " not found");
  }
  if (!job.ok()) return job.error();
  if (!ArtifactLooksLike(ref.artifact_name(), expected)) {
    return Precondition(path + ".artifact.artifact_name: \"" + ref.artifact_name() + "\" is not a " +
                        KindLabel(expected) + " file; " + type + " needs a " + KindLabel(expected) + " here");
  }
  if (job->state == storage::JobState::kFailed || job->state == storage::JobState::kCancelled) {
    return Precondition(path + ".artifact.job_id: job " + job->id + " " + std::string(storage::JobStateName(job->state)) +
                        (job->error ? " (" + job->error->message + ")" : "") + "; it will not produce " +
                        ref.artifact_name());
  }
  if (job->state == storage::JobState::kSucceeded) {
    auto artifacts = store_.ListArtifacts(job->id);
    if (!artifacts.ok()) return artifacts.error();
    const bool found = std::any_of(artifacts->begin(), artifacts->end(),
                                   [&](const auto& a) { return a.name == ref.artifact_name(); });
    if (!found) {
      std::string names;
      for (const auto& a : *artifacts) names += (names.empty() ? "" : ", ") + a.name;
      return Precondition(path + ".artifact.artifact_name: job " + job->id + " has no artifact \"" +
                          ref.artifact_name() + "\" (it has: " + (names.empty() ? "none" : names) + ")");
    }
  }
  if (std::find(record->depends_on.begin(), record->depends_on.end(), job->id) == record->depends_on.end()) {
    record->depends_on.push_back(job->id);
  }
  return Status::Ok();
}

Status JobServiceImpl::ResolveInputs(const Caller& caller, const v1::SubmitJobRequest& request,
                                     storage::JobRecord* record) {
  if (auto st = ResolveInput(caller, "inputs[0]", request.inputs(0), PrimaryKind(request.type()), record); !st.ok()) {
    return st;
  }
  const v1::JobParams& params = request.params();
  if (request.type() == v1::JOB_TYPE_FIT_PIPES && params.fit_pipes().has_site_catalog()) {
    return ResolveInput(caller, "params.fit_pipes.site_catalog", params.fit_pipes().site_catalog(),
                        storage::DatasetKind::kPipeCatalog, record);
  }
  if (request.type() == v1::JOB_TYPE_MEASURE && params.measure().has_design()) {
    return ResolveInput(caller, "params.measure.design", params.measure().design(), storage::DatasetKind::kDesignModel,
                        record);
  }
  if (request.type() == v1::JOB_TYPE_BIM_UPDATE) {
    return ResolveInput(caller, "params.bim_update.design", params.bim_update().design(),
                        storage::DatasetKind::kDesignModel, record);
  }
  return Status::Ok();
}

Result<v1::Job> JobServiceImpl::Describe(const storage::JobRecord& record, bool with_messages) {
  JobDetails details;
  if (with_messages) {
    std::deque<storage::JobMessageRecord> latest;
    int64_t after = 0;
    while (true) {
      auto page = store_.ListJobMessages(record.id, after, kMessagePage);
      if (!page.ok()) return page.error();
      for (auto& m : *page) {
        after = m.seq;
        latest.push_back(std::move(m));
        if (latest.size() > kMessagesInJob) latest.pop_front();
      }
      if (page->size() < static_cast<size_t>(kMessagePage)) break;
    }
    details.messages.assign(latest.begin(), latest.end());
  }
  if (record.state == storage::JobState::kSucceeded) {
    auto artifacts = store_.ListArtifacts(record.id);
    if (!artifacts.ok()) return artifacts.error();
    details.artifacts = std::move(*artifacts);
    storage::DatasetFilter filter;
    filter.source_job_id = record.id;
    storage::PageRequest page;
    page.page_size = storage::kMaxPageSize;
    auto outputs = store_.ListDatasets(filter, page);
    if (!outputs.ok()) return outputs.error();
    for (const auto& d : outputs->items) details.output_dataset_ids.push_back(d.id);
  }
  return ToProtoJob(record, details);
}

grpc::Status JobServiceImpl::SubmitJob(grpc::ServerContext* context, const v1::SubmitJobRequest* request,
                                       v1::Job* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  if (auto st = api::ValidateJobParams(*request); !st.ok()) return ToStatus(st.error());
  storage::JobRecord record;
  record.id = storage::NewId(storage::IdKind::kJob);
  record.type = api::JobTypeName(request->type());
  record.params = request->SerializeAsString();
  record.priority = request->priority();
  record.owner = caller->owner;
  if (auto st = ResolveInputs(*caller, *request, &record); !st.ok()) return ToStatus(st.error());
  if (!record.depends_on.empty()) {
    std::string waiting;
    for (const auto& id : record.depends_on) waiting += (waiting.empty() ? "" : ", ") + id;
    record.stage = "waiting for " + waiting;
  }
  auto inserted = store_.InsertJob(record);
  if (!inserted.ok()) return ToStatus(inserted.error());
  spdlog::info("job {}: submitted ({}, priority {}, inputs {}{})", inserted->id, inserted->type, inserted->priority,
               inserted->input_dataset_ids.size() + inserted->depends_on.size(),
               record.depends_on.empty() ? "" : ", " + record.stage);
  if (options_.on_submit) options_.on_submit();
  auto job = Describe(*inserted, true);
  if (!job.ok()) return ToStatus(job.error());
  *response = std::move(*job);
  return grpc::Status::OK;
}

grpc::Status JobServiceImpl::GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                                    v1::Job* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto record = OwnedJob(*caller, request->id(), "id");
  if (!record.ok()) return ToStatus(record.error());
  auto job = Describe(*record, true);
  if (!job.ok()) return ToStatus(job.error());
  *response = std::move(*job);
  return grpc::Status::OK;
}

grpc::Status JobServiceImpl::ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                                      v1::ListJobsResponse* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  int page_size = request->page_size() == 0 ? kDefaultPageSize : request->page_size();
  if (page_size < 1 || page_size > storage::kMaxPageSize) {
    return ToStatus(Invalid("page_size: must be 0 (= 50) or 1..1000, got " + std::to_string(request->page_size())));
  }
  storage::JobFilter filter;
  filter.owner = caller->owner;
  if (request->state() != v1::JOB_STATE_UNSPECIFIED) {
    filter.state = FromProtoState(request->state());
    if (!filter.state) return ToStatus(Invalid("state: unknown job state " + std::to_string(request->state())));
  }
  if (request->type() != v1::JOB_TYPE_UNSPECIFIED) {
    filter.type = api::JobTypeName(request->type());
    if (filter.type.empty()) return ToStatus(Invalid("type: unknown job type " + std::to_string(request->type())));
  }
  storage::PageRequest page;
  page.page_size = page_size;
  page.page_token = request->page_token();
  auto listed = store_.ListJobs(filter, page);
  if (!listed.ok()) return ToStatus(listed.error());
  // Lists carry no messages (GetJob and WatchJob do), so a page stays small.
  for (const auto& record : listed->items) {
    auto job = Describe(record, false);
    if (!job.ok()) return ToStatus(job.error());
    *response->add_jobs() = std::move(*job);
  }
  response->set_next_page_token(listed->next_page_token);
  return grpc::Status::OK;
}

grpc::Status JobServiceImpl::CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                                       v1::Job* response) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto record = OwnedJob(*caller, request->id(), "id");
  if (!record.ok()) return ToStatus(record.error());
  auto cancelled = store_.CancelJob(record->id);
  if (!cancelled.ok()) return ToStatus(cancelled.error());
  spdlog::info("job {}: cancel requested ({})", record->id, storage::JobStateName(cancelled->state));
  auto job = Describe(*cancelled, true);
  if (!job.ok()) return ToStatus(job.error());
  *response = std::move(*job);
  return grpc::Status::OK;
}

void JobServiceImpl::StopWatches() {
  std::lock_guard<std::mutex> lock(stop_mutex_);
  stopping_ = true;
  stop_cv_.notify_all();
}

bool JobServiceImpl::WaitForChange(grpc::ServerContext* context) {
  std::unique_lock<std::mutex> lock(stop_mutex_);
  stop_cv_.wait_for(lock, options_.watch_poll, [this] { return stopping_; });
  return !stopping_ && !context->IsCancelled();
}

grpc::Status JobServiceImpl::WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                                      grpc::ServerWriter<v1::JobEvent>* writer) {
  auto caller = auth_.Authenticate(*context);
  if (!caller.ok()) return ToStatus(caller.error());
  auto record = OwnedJob(*caller, request->id(), "id");
  if (!record.ok()) return ToStatus(record.error());
  auto slot = streams_.TryAcquire();
  if (!slot) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "too many watches and downloads in progress (" + std::to_string(streams_.capacity()) +
                            "); poll GetJob or retry shortly");
  }
  int64_t last_seq = 0;
  bool first = true;
  v1::JobState last_state = v1::JOB_STATE_UNSPECIFIED;
  std::string last_stage;
  double last_fraction = -1.0;
  while (true) {
    auto current = store_.GetJob(record->id);
    if (!current.ok()) return ToStatus(current.error());
    v1::JobEvent event;
    event.set_job_id(current->id);
    SetTimestamp(current->updated_at_us, event.mutable_time());
    event.set_state(ToProtoState(current->state));
    event.set_stage(current->stage);
    event.set_fraction(current->fraction);
    // The first event carries every message so far; later ones the new ones.
    while (true) {
      auto messages = store_.ListJobMessages(current->id, last_seq, kMessagePage);
      if (!messages.ok()) return ToStatus(messages.error());
      for (const auto& m : *messages) {
        *event.add_new_messages() = ToProtoMessage(m);
        last_seq = m.seq;
      }
      if (messages->size() < static_cast<size_t>(kMessagePage)) break;
    }
    const bool final_state = IsTerminal(event.state());
    if (final_state) {
      auto job = Describe(*current, false);
      if (!job.ok()) return ToStatus(job.error());
      if (job->has_error()) *event.mutable_error() = job->error();
      *event.mutable_artifacts() = job->artifacts();
    }
    const bool changed = first || event.state() != last_state || event.stage() != last_stage ||
                         event.fraction() != last_fraction || event.new_messages_size() > 0;
    if (changed && !writer->Write(event)) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    if (final_state) return grpc::Status::OK;
    first = false;
    last_state = event.state();
    last_stage = event.stage();
    last_fraction = event.fraction();
    if (!WaitForChange(context)) {
      if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down; watch again after it restarts");
    }
  }
}

}  // namespace asbuilt::services
