// What a handler starts from: the job's SubmitJobRequest (JobRecord.params
// is the validated request, serialized) and its inputs resolved to blobs on
// disk. An input is a dataset (its first file) or another job's artifact (a
// dependency the scheduler saw succeed before it claimed this job).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "asbuilt/v1/jobs.pb.h"
#include "core/common/error.h"
#include "server/storage/blob_store.h"
#include "server/storage/metadata_store.h"

namespace asbuilt::handlers {

struct ResolvedInput {
  enum class Source { kDataset, kArtifact };
  Source source = Source::kDataset;
  std::filesystem::path path;  // the blob (read-only); its name is a hash, not the file's name
  // Known for datasets; for an artifact, from the dataset its job
  // registered from it, else from its media type (PLY/LAS/PCD -> point
  // cloud); nullopt when neither says.
  std::optional<storage::DatasetKind> kind;
  // The dataset's name; for an artifact, the name of the dataset registered
  // from it, else "<artifact> of <job id>".
  std::string display_name;
  std::string file_name;     // the dataset file's name, or the artifact name (has the extension)
  std::string format;        // DatasetMetadata.format ("ply", "las", "xyz", ...); "" when unknown
  std::string media_type;
  std::string sha256;
  uint64_t size = 0;
  std::string dataset_id;     // kDataset; for an artifact, the dataset registered from it if any
  std::string job_id;         // kArtifact: the job that wrote it
  std::string artifact_name;  // kArtifact
  std::string metadata;       // serialized v1::DatasetMetadata when a dataset record exists
};

// The job's request. kInvalidArgument when the params bytes are not a
// SubmitJobRequest (a record written by something other than the API).
Result<v1::SubmitJobRequest> ParseJobRequest(const storage::JobRecord& job);

// One input. `field` names it in errors ("inputs[0]"). Errors:
// kInvalidArgument for an input naming neither source, kNotFound for an
// unknown dataset or job, kFailedPrecondition for a dataset without a file,
// a job without that artifact ("job job_x has no artifact cloud.ply") or a
// blob missing from the store.
Result<ResolvedInput> ResolveJobInput(storage::MetadataStore& store, const storage::BlobStore& blobs,
                                      const v1::JobInput& input, const std::string& field);

// Every input of the request, in order.
Result<std::vector<ResolvedInput>> ResolveJobInputs(storage::MetadataStore& store,
                                                    const storage::BlobStore& blobs,
                                                    const v1::SubmitJobRequest& request);

// "dataset ds_x (scan.las)" or "artifact cloud.ply of job job_x": how
// messages and errors name an input.
std::string DescribeInput(const ResolvedInput& input);

}  // namespace asbuilt::handlers
