// Between the store's plain records and the API's messages. The store keeps
// protobuf bytes opaque (job specs, dataset metadata); this is the one place
// that parses them back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asbuilt/v1/artifacts.pb.h"
#include "asbuilt/v1/datasets.pb.h"
#include "asbuilt/v1/jobs.pb.h"
#include "core/common/error.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::services {

void SetTimestamp(int64_t micros_since_epoch, google::protobuf::Timestamp* out);

v1::DatasetKind ToProtoKind(storage::DatasetKind kind);
std::optional<storage::DatasetKind> FromProtoKind(v1::DatasetKind kind);  // nullopt for UNSPECIFIED/unknown
// "POINT_CLOUD" for messages.
std::string KindLabel(storage::DatasetKind kind);

v1::JobState ToProtoState(storage::JobState state);
std::optional<storage::JobState> FromProtoState(v1::JobState state);
v1::MessageLevel ToProtoLevel(storage::MessageLevel level);

v1::Dataset ToProtoDataset(const storage::DatasetRecord& record);
v1::Artifact ToProtoArtifact(const storage::ArtifactRecord& record);
v1::JobMessage ToProtoMessage(const storage::JobMessageRecord& record);

// What a Job message shows beside the job record itself.
struct JobDetails {
  std::vector<storage::JobMessageRecord> messages;  // newest 100 at most, oldest first
  std::vector<storage::ArtifactRecord> artifacts;
  std::vector<std::string> output_dataset_ids;
};
// kInternal when the stored spec does not parse (a corrupt row).
Result<v1::Job> ToProtoJob(const storage::JobRecord& record, const JobDetails& details);

}  // namespace asbuilt::services
