#include "server/handlers/job_inputs.h"

#include "asbuilt/v1/datasets.pb.h"
#include "server/inspect/dataset_inspector.h"

namespace asbuilt::handlers {
namespace {

Error WithField(const std::string& field, const Error& e) { return MakeError(e.code, field + ": " + e.message); }

// The blob behind a record: kFailedPrecondition when the store lost it (a
// record without its bytes is a broken store, not a bad request).
Status ResolveBlob(const storage::BlobStore& blobs, const std::string& field, ResolvedInput& input) {
  auto path = blobs.Path(input.sha256);
  if (!path.ok()) {
    const Error& e = path.error();
    return MakeError(e.code == ErrorCode::kNotFound ? ErrorCode::kFailedPrecondition : e.code,
                     field + ": the bytes of " + DescribeInput(input) + " are not in the blob store (" + e.message +
                         ")");
  }
  input.path = std::move(path.value());
  return Status::Ok();
}

std::string FormatOf(const std::string& metadata) {
  v1::DatasetMetadata parsed;
  if (metadata.empty() || !parsed.ParseFromString(metadata)) return "";
  return parsed.format();
}

Result<ResolvedInput> ResolveDataset(storage::MetadataStore& store, const storage::BlobStore& blobs,
                                     const std::string& id, const std::string& field) {
  auto record = store.GetDataset(id);
  if (!record.ok()) return WithField(field + ".dataset_id", record.error());
  ResolvedInput input;
  input.source = ResolvedInput::Source::kDataset;
  input.kind = record->kind;
  input.display_name = record->name;
  input.dataset_id = record->id;
  input.metadata = record->metadata;
  input.format = FormatOf(record->metadata);
  if (record->files.empty()) {
    return MakeError(ErrorCode::kFailedPrecondition, field + ": dataset " + id + " has no file");
  }
  const storage::DatasetFile& file = record->files.front();
  input.file_name = file.name;
  input.media_type = file.media_type;
  input.sha256 = file.sha256;
  input.size = file.size;
  if (Status s = ResolveBlob(blobs, field, input); !s.ok()) return s.error();
  return input;
}

// The dataset a job registered from one of its artifacts (preprocess does),
// which knows the artifact's kind and format.
Result<std::optional<storage::DatasetRecord>> RegisteredFrom(storage::MetadataStore& store, const std::string& job_id,
                                                             const std::string& artifact_name) {
  storage::DatasetFilter filter;
  filter.source_job_id = job_id;
  storage::PageRequest page{.page_size = 100, .page_token = ""};
  while (true) {
    auto listed = store.ListDatasets(filter, page);
    if (!listed.ok()) return listed.error();
    for (auto& dataset : listed->items) {
      if (dataset.source_artifact == artifact_name) return std::optional(std::move(dataset));
    }
    if (listed->next_page_token.empty()) return std::optional<storage::DatasetRecord>();
    page.page_token = listed->next_page_token;
  }
}

std::optional<storage::DatasetKind> KindFromMediaType(const std::string& media_type) {
  for (const char* format : {"ply", "las", "pcd"}) {
    if (media_type == inspect::MediaTypeForFormat(format)) return storage::DatasetKind::kPointCloud;
  }
  return std::nullopt;
}

Result<ResolvedInput> ResolveArtifact(storage::MetadataStore& store, const storage::BlobStore& blobs,
                                      const v1::ArtifactRef& ref, const std::string& field) {
  auto job = store.GetJob(ref.job_id());
  if (!job.ok()) return WithField(field + ".artifact.job_id", job.error());
  auto artifacts = store.ListArtifacts(ref.job_id());
  if (!artifacts.ok()) return WithField(field + ".artifact", artifacts.error());
  const storage::ArtifactRecord* found = nullptr;
  for (const auto& artifact : *artifacts) {
    if (artifact.name == ref.artifact_name()) found = &artifact;
  }
  if (found == nullptr) {
    return MakeError(ErrorCode::kFailedPrecondition, field + ": job " + ref.job_id() + " (" +
                                                         std::string(storage::JobStateName(job->state)) +
                                                         ") has no artifact " + ref.artifact_name());
  }
  ResolvedInput input;
  input.source = ResolvedInput::Source::kArtifact;
  input.job_id = ref.job_id();
  input.artifact_name = found->name;
  input.display_name = found->name + " of " + ref.job_id();
  input.file_name = found->name;
  input.media_type = found->media_type;
  input.sha256 = found->sha256;
  input.size = found->size;
  auto registered = RegisteredFrom(store, ref.job_id(), found->name);
  if (!registered.ok()) return WithField(field + ".artifact", registered.error());
  if (registered->has_value() && (*registered)->files.size() == 1 && (*registered)->files[0].sha256 == found->sha256) {
    input.kind = (*registered)->kind;
    input.display_name = (*registered)->name;
    input.dataset_id = (*registered)->id;
    input.metadata = (*registered)->metadata;
    input.format = FormatOf(input.metadata);
  } else {
    input.kind = KindFromMediaType(found->media_type);
  }
  if (Status s = ResolveBlob(blobs, field, input); !s.ok()) return s.error();
  return input;
}

}  // namespace

Result<v1::SubmitJobRequest> ParseJobRequest(const storage::JobRecord& job) {
  v1::SubmitJobRequest request;
  if (!request.ParseFromString(job.params)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "job " + job.id + ": its parameters (" + std::to_string(job.params.size()) +
                         " bytes) are not a SubmitJobRequest");
  }
  return request;
}

Result<ResolvedInput> ResolveJobInput(storage::MetadataStore& store, const storage::BlobStore& blobs,
                                      const v1::JobInput& input, const std::string& field) {
  switch (input.source_case()) {
    case v1::JobInput::kDatasetId:
      return ResolveDataset(store, blobs, input.dataset_id(), field);
    case v1::JobInput::kArtifact:
      return ResolveArtifact(store, blobs, input.artifact(), field);
    case v1::JobInput::SOURCE_NOT_SET:
      break;
  }
  return MakeError(ErrorCode::kInvalidArgument, field + ": must name a dataset_id or an artifact");
}

Result<std::vector<ResolvedInput>> ResolveJobInputs(storage::MetadataStore& store, const storage::BlobStore& blobs,
                                                    const v1::SubmitJobRequest& request) {
  std::vector<ResolvedInput> inputs;
  inputs.reserve(static_cast<size_t>(request.inputs_size()));
  for (int i = 0; i < request.inputs_size(); ++i) {
    auto input = ResolveJobInput(store, blobs, request.inputs(i), "inputs[" + std::to_string(i) + "]");
    if (!input.ok()) return input.error();
    inputs.push_back(std::move(input.value()));
  }
  return inputs;
}

std::string DescribeInput(const ResolvedInput& input) {
  if (input.source == ResolvedInput::Source::kArtifact) {
    return "artifact " + input.artifact_name + " of job " + input.job_id;
  }
  return "dataset " + input.dataset_id + " (" + input.display_name + ")";
}

}  // namespace asbuilt::handlers
