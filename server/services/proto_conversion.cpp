#include "server/services/proto_conversion.h"

#include "server/api/job_type_names.h"
#include "server/api/status_mapping.h"

namespace asbuilt::services {

void SetTimestamp(int64_t micros_since_epoch, google::protobuf::Timestamp* out) {
  if (micros_since_epoch <= 0) return;
  out->set_seconds(micros_since_epoch / 1'000'000);
  out->set_nanos(static_cast<int32_t>((micros_since_epoch % 1'000'000) * 1000));
}

v1::DatasetKind ToProtoKind(storage::DatasetKind kind) {
  switch (kind) {
    case storage::DatasetKind::kPointCloud: return v1::DATASET_KIND_POINT_CLOUD;
    case storage::DatasetKind::kImageSet: return v1::DATASET_KIND_IMAGE_SET;
    case storage::DatasetKind::kDesignModel: return v1::DATASET_KIND_DESIGN_MODEL;
    case storage::DatasetKind::kPipeCatalog: return v1::DATASET_KIND_PIPE_CATALOG;
  }
  return v1::DATASET_KIND_UNSPECIFIED;
}

std::optional<storage::DatasetKind> FromProtoKind(v1::DatasetKind kind) {
  switch (kind) {
    case v1::DATASET_KIND_POINT_CLOUD: return storage::DatasetKind::kPointCloud;
    case v1::DATASET_KIND_IMAGE_SET: return storage::DatasetKind::kImageSet;
    case v1::DATASET_KIND_DESIGN_MODEL: return storage::DatasetKind::kDesignModel;
    case v1::DATASET_KIND_PIPE_CATALOG: return storage::DatasetKind::kPipeCatalog;
    default: return std::nullopt;
  }
}

std::string KindLabel(storage::DatasetKind kind) {
  std::string name = v1::DatasetKind_Name(ToProtoKind(kind));
  constexpr std::string_view kPrefix = "DATASET_KIND_";
  if (name.starts_with(kPrefix)) name.erase(0, kPrefix.size());
  return name;
}

v1::JobState ToProtoState(storage::JobState state) {
  switch (state) {
    case storage::JobState::kQueued: return v1::JOB_STATE_QUEUED;
    case storage::JobState::kRunning: return v1::JOB_STATE_RUNNING;
    case storage::JobState::kSucceeded: return v1::JOB_STATE_SUCCEEDED;
    case storage::JobState::kFailed: return v1::JOB_STATE_FAILED;
    case storage::JobState::kCancelled: return v1::JOB_STATE_CANCELLED;
  }
  return v1::JOB_STATE_UNSPECIFIED;
}

std::optional<storage::JobState> FromProtoState(v1::JobState state) {
  switch (state) {
    case v1::JOB_STATE_QUEUED: return storage::JobState::kQueued;
    case v1::JOB_STATE_RUNNING: return storage::JobState::kRunning;
    case v1::JOB_STATE_SUCCEEDED: return storage::JobState::kSucceeded;
    case v1::JOB_STATE_FAILED: return storage::JobState::kFailed;
    case v1::JOB_STATE_CANCELLED: return storage::JobState::kCancelled;
    default: return std::nullopt;
  }
}

v1::MessageLevel ToProtoLevel(storage::MessageLevel level) {
  switch (level) {
    case storage::MessageLevel::kInfo: return v1::MESSAGE_LEVEL_INFO;
    case storage::MessageLevel::kWarning: return v1::MESSAGE_LEVEL_WARNING;
    case storage::MessageLevel::kError: return v1::MESSAGE_LEVEL_ERROR;
  }
  return v1::MESSAGE_LEVEL_INFO;
}

v1::Dataset ToProtoDataset(const storage::DatasetRecord& record) {
  v1::Dataset out;
  out.set_id(record.id);
  out.set_name(record.name);
  out.set_kind(ToProtoKind(record.kind));
  uint64_t size = 0;
  for (const auto& file : record.files) size += file.size;
  out.set_size_bytes(size);
  if (record.files.size() == 1) out.set_sha256(record.files.front().sha256);
  SetTimestamp(record.created_at_us, out.mutable_create_time());
  // Metadata written by this server always parses; a row that does not is
  // shown without it rather than failing every listing that includes it.
  if (!record.metadata.empty()) (void)out.mutable_metadata()->ParseFromString(record.metadata);
  if (!record.source_job_id.empty()) {
    out.mutable_provenance()->set_job_id(record.source_job_id);
    out.mutable_provenance()->set_artifact_name(record.source_artifact);
  }
  return out;
}

v1::Artifact ToProtoArtifact(const storage::ArtifactRecord& record) {
  v1::Artifact out;
  out.set_name(record.name);
  out.set_media_type(record.media_type);
  out.set_size_bytes(record.size);
  out.set_sha256(record.sha256);
  out.set_job_id(record.job_id);
  SetTimestamp(record.created_at_us, out.mutable_create_time());
  return out;
}

v1::JobMessage ToProtoMessage(const storage::JobMessageRecord& record) {
  v1::JobMessage out;
  SetTimestamp(record.time_us, out.mutable_time());
  out.set_level(ToProtoLevel(record.level));
  out.set_text(record.text);
  return out;
}

Result<v1::Job> ToProtoJob(const storage::JobRecord& record, const JobDetails& details) {
  v1::Job out;
  if (!out.mutable_spec()->ParseFromString(record.params)) {
    return MakeError(ErrorCode::kInternal, "job " + record.id + ": its stored request does not parse");
  }
  out.set_id(record.id);
  out.set_type(api::ParseJobTypeName(record.type));
  out.set_state(ToProtoState(record.state));
  out.set_stage(record.stage);
  out.set_fraction(record.fraction);
  for (const auto& m : details.messages) *out.add_messages() = ToProtoMessage(m);
  if (record.error) api::FillErrorInfo(*record.error, record.stage, out.mutable_error());
  SetTimestamp(record.created_at_us, out.mutable_create_time());
  SetTimestamp(record.started_at_us, out.mutable_start_time());
  SetTimestamp(record.finished_at_us, out.mutable_finish_time());
  // The store counts interruptions (each one ended a run); the API counts
  // runs started, which is one more once the current or last run began.
  const bool in_or_after_a_run = record.state != storage::JobState::kQueued && record.started_at_us > 0;
  out.set_attempts(static_cast<uint32_t>(record.attempts + (in_or_after_a_run ? 1 : 0)));
  for (const auto& a : details.artifacts) *out.add_artifacts() = ToProtoArtifact(a);
  for (const auto& id : details.output_dataset_ids) out.add_output_dataset_ids(id);
  return out;
}

}  // namespace asbuilt::services
